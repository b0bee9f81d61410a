// Seconds to a steady-clock duration: exact in range, saturated past int64 nanoseconds (1e10 s is 1e19 ns,
// beyond 2^63), so now() plus a huge timeout lies in the future, not the past.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "ntvarm/node/saturating_seconds.hpp"

namespace ntvarm::node {
namespace {

using Clock = std::chrono::steady_clock;

TEST(SaturatingSeconds, ConvertsInRangeAndSaturatesBeyond) {
  EXPECT_EQ(seconds_to_ns(1.5), std::chrono::nanoseconds(1'500'000'000));
  EXPECT_EQ(seconds_to_ns(0.0), std::chrono::nanoseconds(0));
  EXPECT_EQ(seconds_to_ns(-3.0), std::chrono::nanoseconds(0));
  EXPECT_EQ(seconds_to_ns(std::nan("")), std::chrono::nanoseconds(0));
  EXPECT_EQ(seconds_to_ns(1e10), kLongestWait);
  EXPECT_EQ(seconds_to_ns(1e300), kLongestWait);
  EXPECT_EQ(seconds_to_ns(INFINITY), kLongestWait);
  // 100 years (365-day years) is 3.1536e18 ns.
  EXPECT_EQ(kLongestWait.count(), 3'153'600'000'000'000'000LL);
}

TEST(SaturatingSeconds, AHugeTimeoutIsADeadlineInTheFutureEvenAddedTwice) {
  const auto now = Clock::now();
  const auto deadline = now + seconds_to_ns(1e10);
  EXPECT_GT(deadline, now + std::chrono::hours(24 * 365 * 99));
  const auto again = Clock::now() + (deadline - now);  // what is left, added to a later now()
  EXPECT_GT(again, deadline - std::chrono::seconds(1));
}

}  // namespace
}  // namespace ntvarm::node
