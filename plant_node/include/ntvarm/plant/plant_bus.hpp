// The plant's DDS endpoints: its participant, the topics it writes (joint state, plant status, node status)
// and reads (joint commands, plant events, simulation control), and the waitsets its loop blocks on.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/plant/plant_node.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::plant {

struct PlantBus {
  // Waitset tokens.
  static constexpr std::int64_t kCommandToken = 1;
  static constexpr std::int64_t kControlToken = 2;
  static constexpr std::int64_t kEventToken = 3;

  explicit PlantBus(const PlantOptions& o);

  transport::Participant participant;
  transport::Topic<msg::JointState> state_topic;
  transport::Topic<msg::JointCommand> command_topic;
  transport::Topic<msg::PlantStatus> status_topic;
  transport::Topic<msg::PlantEvent> event_topic;
  transport::Topic<msg::SimControl> control_topic;
  transport::Topic<msg::NodeStatus> node_topic;
  transport::Writer<msg::JointState> state_writer;
  transport::Reader<msg::JointCommand> command_reader;
  transport::Writer<msg::PlantStatus> status_writer;
  transport::Reader<msg::PlantEvent> event_reader;
  transport::Reader<msg::SimControl> control_reader;
  NodeStatusWriter node_status;
  // Everything the loop reacts to, so a step blocks once and learns in the same call whether a command, a
  // control request or a plant event came in: nothing is polled per step.
  transport::WaitSet waitset;
  // While paused only control requests matter; a pending command must not make the pause spin.
  transport::WaitSet pause_waitset;
};

// While alive, the commands are taken in DDS's receive thread: the command reader calls `on_data` instead of
// waking the waitset. Declare it before the lock its callback takes: it is removed after that lock is
// released, and removing it waits for a call in progress.
class CommandsInReceiveThread {
 public:
  CommandsInReceiveThread(PlantBus& bus, std::function<void()> on_data);
  ~CommandsInReceiveThread();
  CommandsInReceiveThread(const CommandsInReceiveThread&) = delete;
  CommandsInReceiveThread& operator=(const CommandsInReceiveThread&) = delete;

 private:
  PlantBus& bus_;
};

}  // namespace ntvarm::plant
