// A node's NodeStatus on the bus (latched): READY, RUNNING, FINISHED or FAILED, with the node's name, role,
// robot, the step it is at and a short detail. The launcher and the other nodes read it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "ntvarm/transport/transport.hpp"

namespace ntvarm {

class NodeStatusWriter {
 public:
  /// `node`: the node's name (at most 32 bytes, as the message's key); `role`: "plant", "controller", ...
  NodeStatusWriter(const transport::Participant& participant, const transport::Topic<msg::NodeStatus>& topic,
                   std::string node, std::string role, std::uint32_t robot_id = 0);

  /// Writes the status; the detail is cut to fit the message. A node must outlive its readers: a write that
  /// fails is counted in `failures` (and logged), not thrown (see publish_or_count). Returns whether it
  /// went out.
  bool publish(msg::NodeState state, std::uint64_t step, std::string_view detail, std::uint64_t& failures);

  const transport::Writer<msg::NodeStatus>& writer() const { return writer_; }

 private:
  transport::Writer<msg::NodeStatus> writer_;
  std::string node_, role_, run_id_;  // run_id_: from the participant's run partition
  std::uint32_t robot_id_;
};

}  // namespace ntvarm
