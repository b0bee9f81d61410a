// RequestLedger: a request id is acted on once; repeats get the first verdict; pending ones none.
#include <gtest/gtest.h>

#include <string>

#include "ntvarm/node/request_ledger.hpp"

namespace {

using ntvarm::node::RequestLedger;

TEST(RequestLedger, ActsOnceAndAnswersRepeatsWithTheFirstVerdict) {
  RequestLedger<std::string> ledger;
  EXPECT_TRUE(ledger.first_time(7));
  EXPECT_FALSE(ledger.first_time(7));
  EXPECT_FALSE(ledger.verdict(7).has_value());  // pending: no answer yet
  ledger.decide(7, "accepted");
  ledger.decide(7, "superseded");  // decided once
  EXPECT_EQ(ledger.verdict(7), "accepted");
  EXPECT_FALSE(ledger.first_time(7));
  // Id 0 is "no id": always acted on, never remembered.
  EXPECT_TRUE(ledger.first_time(0));
  EXPECT_TRUE(ledger.first_time(0));
  ledger.decide(0, "x");
  EXPECT_FALSE(ledger.verdict(0).has_value());
}

TEST(RequestLedger, ForgetsTheOldestBeyondItsCapacity) {
  RequestLedger<int> ledger(3);
  for (std::uint64_t id = 1; id <= 4; ++id) ASSERT_TRUE(ledger.first_time(id));
  EXPECT_TRUE(ledger.first_time(1));   // forgotten: acted on again
  EXPECT_FALSE(ledger.first_time(4));  // still known
}

}  // namespace
