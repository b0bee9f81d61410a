// How viz_node without --run-id picks the run to watch: from the NodeStatus of nodes announcing themselves
// (each participant announcing its node name, as the nodes do), on this process's private test domain.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "../support/announced_node.hpp"
#include "ntvarm/transport/transport.hpp"
#include "ntvarm/viz/run_finder.hpp"

namespace ntvarm::viz {
namespace {

namespace tp = transport;
using namespace std::chrono_literals;

using testing::AnnouncedNode;

class RunFinderTest : public ::testing::Test {
 protected:
  RunFinderTest() : domain(tp::test_domain_id(), tp::loopback_config()), viewer(domain) {}
  // Polls with a clock that advances 100 ms a call, for up to `calls` calls.
  std::optional<FoundRun> find(RunFinder& f, int calls) {
    for (int i = 0; i < calls; ++i) {
      now += 100ms;
      if (auto r = f.poll(50ms, now)) return r;
    }
    return std::nullopt;
  }
  tp::Domain domain;
  tp::Participant viewer;
  RunFinder::Clock::time_point now{};
};

TEST_F(RunFinderTest, TakesTheRunOfTheReadyNodesOnlyAfterTheSettleTime) {
  AnnouncedNode plant(domain, "plant", "r1", ntvarm_msg_NODE_READY, "plant");
  AnnouncedNode done(domain, "old_plant", "r0", ntvarm_msg_NODE_FINISHED,
                     "plant");  // a finished run does not count
  RunFinder finder(viewer, 300ms);
  const auto frozen = now;
  for (int i = 0; i < 40; ++i) EXPECT_FALSE(finder.poll(50ms, frozen));  // the clock never passes settle
  const auto found = find(finder, 100);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->run_id, "r1");
  ASSERT_EQ(found->nodes.size(), 1u);
  EXPECT_NE(found->nodes[0].find("'plant'"), std::string::npos) << found->nodes[0];
}

TEST_F(RunFinderTest, NodesWithoutARunIdAreTheDefaultPartitionsRun) {
  AnnouncedNode plant(domain, "plant", "", ntvarm_msg_NODE_RUNNING, "plant");
  RunFinder finder(viewer, 100ms);
  const auto found = find(finder, 100);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->run_id, "");
}

TEST_F(RunFinderTest, NodesOfTwoRunsAreAmbiguousAndNamed) {
  AnnouncedNode a(domain, "plant_a", "ra", ntvarm_msg_NODE_READY, "plant");
  AnnouncedNode b(domain, "plant_b", "rb", ntvarm_msg_NODE_READY, "plant");
  RunFinder finder(viewer, 10s);  // far longer than the polls below: only seeing both runs ends them
  try {
    for (int i = 0; i < 100; ++i) {
      now += 10ms;
      ASSERT_FALSE(finder.poll(50ms, now));
    }
    FAIL() << "two runs were not noticed";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run ra"), std::string::npos) << what;
    EXPECT_NE(what.find("run rb"), std::string::npos) << what;
    EXPECT_NE(what.find("--run-id"), std::string::npos) << what;
  }
}

// Two launches of one scenario: the same node names, told apart by their run ids.
TEST_F(RunFinderTest, TwoRunsWithTheSameNodeNamesAreAmbiguous) {
  AnnouncedNode a(domain, "plant", "ra", ntvarm_msg_NODE_RUNNING, "plant");
  AnnouncedNode b(domain, "plant", "rb", ntvarm_msg_NODE_RUNNING, "plant");
  RunFinder finder(viewer, 10s);
  try {
    for (int i = 0; i < 100; ++i) {
      now += 10ms;
      ASSERT_FALSE(finder.poll(50ms, now));
    }
    FAIL() << "two runs were not noticed";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run ra"), std::string::npos) << what;
    EXPECT_NE(what.find("run rb"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace ntvarm::viz
