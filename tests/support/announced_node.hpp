// A node that announces itself as the nodes do: its own participant (named as the node, in its run) and its
// latched NodeStatus. For tests of how peers and runs are found.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::testing {

struct AnnouncedNode {
  AnnouncedNode(const transport::Domain& domain, const std::string& name, const std::string& run_id,
                msg::NodeState state, const std::string& kind) {
    transport::ParticipantSettings s;
    s.node_name = name;
    s.run_id = run_id;
    participant = std::make_unique<transport::Participant>(domain, s);
    topic = std::make_unique<transport::Topic<msg::NodeStatus>>(*participant);
    writer = std::make_unique<NodeStatusWriter>(*participant, *topic, name, kind);
    std::uint64_t failures = 0;
    writer->publish(state, 0, "", failures);
  }
  std::unique_ptr<transport::Participant> participant;
  std::unique_ptr<transport::Topic<msg::NodeStatus>> topic;
  std::unique_ptr<NodeStatusWriter> writer;
};

}  // namespace ntvarm::testing
