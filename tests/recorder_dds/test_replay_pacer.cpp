// The schedule of `recorder play` (ReplayPacer): never early, the recorded gaps divided by the rate, catch-up
// after lateness (the timeline is kept), a new schedule after a pause, one message per step while paused.
//
// Bounds: a message is never released before its due time (exact: the pacer only returns once the clock has
// passed it). Upper bounds only separate the right behaviour from the wrong one by a wide margin (>= 150 ms),
// since on the 2 loaded cores of the testbed a thread can be descheduled for ~100 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

#include "ntvarm/recorder/replay_pacer.hpp"

namespace ntvarm::recorder {
namespace {

using Clock = ReplayPacer::Clock;
using std::chrono::milliseconds;

constexpr std::uint64_t kT0 = 1700000000000000000ull;
constexpr std::uint64_t kMs = 1000000ull;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TEST(ReplayPacer, RejectsBadRatesAndSpins) {
  EXPECT_THROW(ReplayPacer(-1.0), std::invalid_argument);
  EXPECT_THROW(ReplayPacer(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(ReplayPacer(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(ReplayPacer(1.0, std::chrono::microseconds(-1)), std::invalid_argument);
}

TEST(ReplayPacer, KeepsTheRecordedGapsDividedByTheRate) {
  for (const double rate : {1.0, 2.0}) {
    for (const auto spin : {std::chrono::microseconds(0), std::chrono::microseconds(2000)}) {
      SCOPED_TRACE(testing::Message() << "rate " << rate << " spin " << spin.count() << " us");
      ReplayPacer pacer(rate, spin);
      RunControl control;
      // The first message sets the schedule, between these two clock reads.
      const auto before = Clock::now();
      ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
      const auto after = Clock::now();
      for (const std::uint64_t log_ms : {10u, 50u, 300u}) {
        ASSERT_EQ(pacer.wait(kT0 + log_ms * kMs, control), ReplayPacer::Outcome::kDue);
        const double due = 1e-3 * static_cast<double>(log_ms) / rate;
        EXPECT_GE(seconds_since(before), due) << "released early";
        EXPECT_LT(seconds_since(after), due + 0.15);
      }
    }
  }
}

TEST(ReplayPacer, RateZeroDoesNotWait) {
  ReplayPacer pacer(0.0);
  RunControl control;
  const auto t0 = Clock::now();
  // 100 messages a second apart: at rate 1 this would take 99 s.
  for (std::uint64_t k = 0; k < 100; ++k)
    ASSERT_EQ(pacer.wait(kT0 + k * 1000 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_LT(seconds_since(t0), 1.0);
}

TEST(ReplayPacer, CatchesUpAfterBeingLateAndKeepsTheTimeline) {
  ReplayPacer pacer(1.0);
  RunControl control;
  const auto before = Clock::now();
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  const auto after = Clock::now();
  std::this_thread::sleep_until(after + milliseconds(800));  // the player was held up for 0.8 s
  // Due at 0.5 s: already late, released at once.
  const auto late = Clock::now();
  ASSERT_EQ(pacer.wait(kT0 + 500 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_LT(seconds_since(late), 0.15);
  // Due at 1.0 s on the recorded timeline (a schedule restarted at the late message would say 1.3 s).
  ASSERT_EQ(pacer.wait(kT0 + 1000 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_GE(seconds_since(before), 1.0);
  EXPECT_LT(seconds_since(after), 1.0 + 0.2);
}

TEST(ReplayPacer, AResumeRestartsTheScheduleFromTheHeldMessage) {
  ReplayPacer pacer(1.0);
  RunControl control;
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  control.pause();
  Clock::time_point resumed;
  std::thread resumer([&] {
    std::this_thread::sleep_for(milliseconds(400));
    resumed = Clock::now();
    control.resume();
  });
  // Due at 0.1 s, held by the pause until ~0.4 s.
  ASSERT_EQ(pacer.wait(kT0 + 100 * kMs, control), ReplayPacer::Outcome::kDue);
  resumer.join();
  const auto released = Clock::now();
  EXPECT_GE(released, resumed);
  // The next one keeps its recorded gap of 0.2 s to the held message, which the pacer released after the
  // resume (and before `released`).
  ASSERT_EQ(pacer.wait(kT0 + 300 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_GE(seconds_since(resumed), 0.2);
  EXPECT_LT(seconds_since(released), 0.2 + 0.15);
}

TEST(ReplayPacer, StepsReleaseOneMessageEachWhilePausedAndStopEndsAWait) {
  ReplayPacer pacer(1.0);
  RunControl control;
  control.pause();
  control.request_step();
  control.request_step();
  // Two steps: two messages, however far apart they were recorded, at once.
  const auto t0 = Clock::now();
  EXPECT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kStepped);
  EXPECT_EQ(pacer.wait(kT0 + 5000 * kMs, control), ReplayPacer::Outcome::kStepped);
  EXPECT_LT(seconds_since(t0), 1.0);
  // No step left: the third is held until the stop.
  std::thread stopper([&] {
    std::this_thread::sleep_for(milliseconds(300));
    control.request_stop();
  });
  EXPECT_EQ(pacer.wait(kT0 + 5001 * kMs, control), ReplayPacer::Outcome::kStopped);
  EXPECT_GE(seconds_since(t0), 0.3);
  stopper.join();
}

TEST(ReplayPacer, RestartBeginsANewScheduleForTheNextPass) {
  ReplayPacer pacer(1.0);
  RunControl control;
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  ASSERT_EQ(pacer.wait(kT0 + 200 * kMs, control), ReplayPacer::Outcome::kDue);
  pacer.restart();
  // The second pass starts at the file's first log time again: due at once, and the next 0.2 s later.
  const auto before = Clock::now();
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  EXPECT_LT(seconds_since(before), 0.15);
  ASSERT_EQ(pacer.wait(kT0 + 200 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_GE(seconds_since(before), 0.2);
}

}  // namespace
}  // namespace ntvarm::recorder
