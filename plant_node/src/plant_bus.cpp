#include "ntvarm/plant/plant_bus.hpp"

namespace ntvarm::plant {

namespace tp = ntvarm::transport;

PlantBus::PlantBus(const PlantOptions& o)
    : participant(tp::node_participant(o.domain_id, o.loopback, o.topic_remap, o.participant)),
      state_topic(participant),
      command_topic(participant),
      status_topic(participant),
      event_topic(participant),
      control_topic(participant),
      node_topic(participant),
      state_writer(participant, state_topic, tp::QosProfile::keep_all()),
      command_reader(participant, command_topic, tp::QosProfile::keep_all()),
      status_writer(participant, status_topic, tp::QosProfile::latched()),
      event_reader(participant, event_topic, tp::QosProfile::keep_all()),
      control_reader(participant, control_topic, tp::QosProfile::keep_all()),
      node_writer(participant, node_topic, tp::QosProfile::latched()),
      waitset(participant),
      pause_waitset(participant) {
  waitset.attach(command_reader, kCommandToken);
  waitset.attach(control_reader, kControlToken);
  waitset.attach(event_reader, kEventToken);
  pause_waitset.attach(control_reader, kControlToken);
}

void PlantBus::publish_node(const PlantOptions& o, msg::NodeState state, std::uint64_t step,
                            const std::string& detail) {
  tp::Sample<msg::NodeStatus> s;
  tp::assign_string(s->node, o.node_name, "node");
  tp::assign_string(s->role, "plant", "role");
  s->robot_id = o.robot_id;
  s->state = state;
  s->step = step;
  tp::assign_string(s->detail, detail.substr(0, 120), "detail");
  node_writer.write(s);
}

}  // namespace ntvarm::plant
