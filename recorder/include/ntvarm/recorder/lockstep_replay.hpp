#pragma once
// `recorder play --lockstep`: a regression harness for controllers. Publishes the recorded JointState samples
// one at a time and, after each, waits for the JointCommand answering that step (same robot_id and step) from
// a live controller, like the lockstep plant does. Every command received is written to the output: an MCAP
// file (channels for the states sent and the commands received, same layout as `record`) or, when the path
// ends in .csv, a CSV of the commands (columns as `export`).
#include <cstdint>
#include <functional>
#include <string>

#include "ntvarm/transport/participant.hpp"

namespace ntvarm::recorder {

class RunControl;

struct LockstepReplayOptions {
  std::uint32_t domain_id = 0;
  bool loopback = true;
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  std::string input;
  std::string output;  // .mcap or .csv
  std::string state_topic = "ntvarm/joint_state";
  std::string command_topic = "ntvarm/joint_command";
  double start_timeout_s =
      10.0;  // wall time to wait for a controller (a reader of states, a writer of commands)
  double step_timeout_s = 2.0;  // wall time to wait for the answer to one state
  // The controller by the node name its participant announces: the first state goes out once its state
  // reader is matched (an observer's reader does not count). Empty: the one controller whose NodeStatus says
  // READY.
  std::string controller;
  std::function<void(const std::string&)> log;
};

struct LockstepReplaySummary {
  std::uint64_t states_sent = 0;
  std::uint64_t commands_received = 0;
  std::uint64_t unanswered_steps = 0;  // states whose command did not come within step_timeout_s
  double wall_time_s = 0.0;
};

// Throws std::runtime_error when the input has no decodable JointState channel on state_topic, when no
// controller appears within start_timeout_s, or on I/O failure.
LockstepReplaySummary lockstep_replay(const LockstepReplayOptions& options, RunControl& control);

}  // namespace ntvarm::recorder
