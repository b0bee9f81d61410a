// node::PeerDirectory with two runs on one domain that use the same node names (two launches of one scenario
// do): each run's node is found in its run, and one run's status never stands for, or ends, the other's.
// Participants announce their node names as the nodes do, on this process's private test domain.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "../support/announced_node.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::node {
namespace {

namespace tp = transport;
using namespace std::chrono_literals;

using testing::AnnouncedNode;

class PeerDirectoryRuns : public ::testing::Test {
 protected:
  PeerDirectoryRuns() : domain(tp::test_domain_id(), tp::loopback_config()), viewer(domain) {}
  tp::Domain domain;
  tp::Participant viewer;
};

TEST_F(PeerDirectoryRuns, TwoRunsWithTheSameNodeNamesDoNotCross) {
  PeerDirectory directory(viewer);
  AnnouncedNode first(domain, "controller", "ra", ntvarm_msg_NODE_READY, "controller");
  ASSERT_TRUE(directory.wait([&] { return directory.not_ready({"controller"}, "ra").empty(); }, 10s));
  // The second run's node of that name, still starting, arrives after the first's READY: keyed by name
  // only it replaced the first, and the first run's plant would wait for a node that is there.
  auto second =
      std::make_unique<AnnouncedNode>(domain, "controller", "rb", ntvarm_msg_NODE_STARTING, "controller");
  ASSERT_TRUE(directory.wait([&] { return directory.find("controller", "rb").has_value(); }, 10s));
  directory.wait([] { return false; }, 200ms);  // whatever else was on its way

  EXPECT_TRUE(directory.not_ready({"controller"}, "ra").empty());
  EXPECT_EQ(directory.not_ready({"controller"}, "rb"), std::vector<std::string>{"controller"});
  EXPECT_EQ(directory.not_ready({"controller"}, ""), std::vector<std::string>{"controller"});  // no run
  EXPECT_EQ(directory.find("controller", "ra")->state, ntvarm_msg_NODE_READY);
  EXPECT_EQ(directory.find("controller", "rb")->state, ntvarm_msg_NODE_STARTING);
  EXPECT_EQ(directory.ready("controller", 0, "ra").size(), 1u);
  EXPECT_TRUE(directory.ready("controller", 0, "rb").empty());
  EXPECT_EQ(directory.peers().size(), 2u);

  // The second run's node becomes ready, then ends: only its own entry changes.
  std::uint64_t failures = 0;
  second->writer->publish(ntvarm_msg_NODE_READY, 1, "", failures);
  ASSERT_TRUE(directory.wait([&] { return directory.not_ready({"controller"}, "rb").empty(); }, 10s));
  second.reset();
  ASSERT_TRUE(directory.wait([&] { return !directory.find("controller", "rb")->alive; }, 10s));
  EXPECT_TRUE(directory.find("controller", "ra")->alive);
  EXPECT_TRUE(directory.not_ready({"controller"}, "ra").empty());
  EXPECT_EQ(failures, 0u);
}

}  // namespace
}  // namespace ntvarm::node
