// Command acceptance: every joint command the plant takes passes here. A command of another robot is
// ignored; a rogue writer's is dropped (RogueWriterMonitor); in lockstep one answering a step already left is
// late; the gate then accepts it (saturated to the torque limits) or rejects it with a reason. Counts all of
// it and the command latency (state published -> its answer taken).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "ntvarm/node/latency_histogram.hpp"
#include "ntvarm/plant/command_gate.hpp"
#include "ntvarm/plant/plant_node.hpp"
#include "ntvarm/plant/rogue_writer_monitor.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::plant {

class CommandIntake {
 public:
  struct Taken {
    bool accepted = false;         // a valid command was accepted into the torque
    bool answers_current = false;  // ... and it answers the state of the current step
    // Lockstep: the selected source answered the current step with a command the gate refused (bad size,
    // not finite, out of limits). That is its answer: waiting out the timeout for another changes nothing.
    bool refused_current = false;
    Taken& operator|=(const Taken& other) {
      accepted = accepted || other.accepted;
      answers_current = answers_current || other.answers_current;
      refused_current = refused_current || other.refused_current;
      return *this;
    }
  };

  CommandIntake(const PlantOptions& options, const transport::Participant& participant,
                const std::string& command_topic);

  /// Takes every command waiting for the plant at `step`, whose state went out at `state_wall_ns` (0: none
  /// yet). In lockstep (exact_step) only a command for the current step is accepted; in realtime any step not
  /// older than the last accepted one is. The accepted torque is written into `tau`.
  Taken take(transport::Reader<msg::JointCommand>& reader, std::uint64_t step, bool exact_step,
             std::int64_t state_wall_ns, Eigen::VectorXd& tau);

  RogueWriterMonitor& rogues() { return rogues_; }
  const RogueWriterMonitor& rogues() const { return rogues_; }
  std::uint64_t applied() const { return applied_; }
  std::uint64_t rejected(Verdict v) const { return rejected_[static_cast<int>(v)]; }
  std::uint64_t late() const { return late_; }
  /// The source named by the last accepted command (empty: none yet).
  const std::string& last_source() const { return last_source_; }
  std::uint64_t saturated() const { return gate_.saturated_count(); }
  const LatencyHistogram& latencies_us() const { return latencies_us_; }

 private:
  static CommandGateConfig gate_config(const PlantOptions& o);

  std::uint32_t robot_id_;
  std::string source_, node_name_, last_source_;
  CommandGate gate_;
  RogueWriterMonitor rogues_;
  Eigen::VectorXd saturated_;
  std::uint64_t applied_ = 0, late_ = 0;
  std::uint64_t rejected_[6] = {};  // by Verdict (index 0 unused)
  LatencyHistogram latencies_us_;   // constant memory, however long the run
};

}  // namespace ntvarm::plant
