#include "ntvarm/node/node_status_writer.hpp"

#include "ntvarm/node/publish_or_count.hpp"

namespace ntvarm {

namespace tp = ntvarm::transport;

namespace {

// The bound of NodeStatus::detail (string<128> in idl/ntvarm.idl).
constexpr std::size_t kDetailBound = 128;

}  // namespace

NodeStatusWriter::NodeStatusWriter(const tp::Participant& participant,
                                   const tp::Topic<msg::NodeStatus>& topic, std::string node,
                                   std::string role, std::uint32_t robot_id)
    // In the default partition, seen by every run on the domain; keyed by (node, run).
    : writer_(participant, topic, tp::QosProfile::latched().across_runs()),
      node_(std::move(node)),
      role_(std::move(role)),
      robot_id_(robot_id) {
  const std::string& partition = participant.run_partition();
  const std::string prefix = tp::kRunPartitionPrefix;
  if (partition.compare(0, prefix.size(), prefix) == 0) run_id_ = partition.substr(prefix.size());
}

bool NodeStatusWriter::publish(msg::NodeState state, std::uint64_t step, std::string_view detail,
                               std::uint64_t& failures) {
  tp::Sample<msg::NodeStatus> s;
  tp::assign_string(s->node, node_, "node");
  tp::assign_string(s->role, role_, "role");
  s->robot_id = robot_id_;
  s->state = state;
  s->step = step;
  tp::assign_string(s->detail, detail.substr(0, kDetailBound), "detail");
  tp::assign_string(s->run_id, run_id_.substr(0, 48), "run_id");
  return publish_or_count(writer_, s, node_, failures);
}

}  // namespace ntvarm
