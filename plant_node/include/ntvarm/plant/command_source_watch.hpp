// Lockstep: whether the node a step's command must come from is still there, by identity. A step whose
// command is late is waited for as long as that node lives: its NodeStatus (PeerDirectory, from the
// participant that announces the node) says neither FAILED nor that it has no writer any more (the node
// ended, or discovery dropped its participant when its lease expired), and the launcher did not stop it at
// a pause (StepPause::stops) that no later pause rejoins. A count of matched endpoints never decides it: a
// stopped (SIGSTOP) or starved process stays matched and announced, and its answer comes when it runs again.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/plant/step_pause.hpp"
#include "ntvarm/transport/participant.hpp"

namespace ntvarm::plant {

class CommandSourceWatch {
 public:
  struct Gone {
    std::string node, why;
  };

  /// `source`: the configured command source (empty: any); `command_writers`: the nodes whose command
  /// writers the plant takes commands from; those of them in `relays` pass the source's commands on (the
  /// wire) and must live as well.
  CommandSourceWatch(const transport::Participant& participant, std::string run_id, std::string source,
                     std::vector<std::string> command_writers, const std::vector<std::string>& relays);

  /// At a pause the plant takes: the nodes the launcher stops there, then those it starts again there.
  void pause_taken(const StepPause& pause);

  /// The node the awaited command depends on that is gone, if one is. `last_source`: the source of the last
  /// accepted command (whose answer is awaited when no source is configured; empty: none yet, then every
  /// command writer is awaited and the step's source is gone only when all of them are).
  std::optional<Gone> gone(const std::string& last_source);
  /// Without a configured source another command writer may answer: whether one of them lives.
  bool another_writer_lives(const std::string& gone_node);
  /// Whether a pause after `step` starts `node` again (the launcher's restart of a stopped node).
  static bool rejoins_after(const std::vector<StepPause>& pauses, std::uint64_t step,
                            const std::string& node);
  /// "'name' (running)" for messages: the node's last announced state.
  std::string describe(const std::string& node);
  const std::string& source() const { return source_; }

 private:
  std::optional<std::string> why_gone(const std::string& node);

  node::PeerDirectory directory_;
  std::string run_id_, source_;
  std::vector<std::string> command_writers_, relays_;  // relays_: the command writers that relay
  std::set<std::string> stopped_;                      // by the launcher at a pause, not started again yet
};

}  // namespace ntvarm::plant
