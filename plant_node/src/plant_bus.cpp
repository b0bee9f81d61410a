#include "ntvarm/plant/plant_bus.hpp"

#include <utility>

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
      state_writer(participant, state_topic, participant.never_blocking()),
      command_reader(participant, command_topic, tp::QosProfile::keep_all()),
      status_writer(participant, status_topic, tp::QosProfile::status_log()),
      event_reader(participant, event_topic, tp::QosProfile::keep_all()),
      control_reader(participant, control_topic, tp::QosProfile::keep_all()),
      node_status(participant, node_topic, o.node_name, "plant", o.robot_id),
      waitset(participant),
      pause_waitset(participant) {
  waitset.attach(command_reader, kCommandToken);
  waitset.attach(control_reader, kControlToken);
  waitset.attach(event_reader, kEventToken);
  pause_waitset.attach(control_reader, kControlToken);
}

CommandsInReceiveThread::CommandsInReceiveThread(PlantBus& bus, std::function<void()> on_data) : bus_(bus) {
  bus_.waitset.detach(PlantBus::kCommandToken);
  bus_.command_reader.set_data_listener(std::move(on_data));
}

CommandsInReceiveThread::~CommandsInReceiveThread() {
  bus_.command_reader.set_data_listener({});
  bus_.waitset.attach(bus_.command_reader, PlantBus::kCommandToken);
}

}  // namespace ntvarm::plant
