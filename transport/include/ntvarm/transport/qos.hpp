#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace ntvarm::transport {

enum class Reliability { reliable, best_effort };
enum class History { keep_last, keep_all };
enum class Durability { volatile_data, transient_local };

// The QoS of a writer or reader (and its publisher/subscriber partitions). A reader matches a writer when
// both share a partition, the reader's reliability is not stricter than the writer's, and the reader's
// durability is not stricter than the writer's.
struct QosProfile {
  Reliability reliability = Reliability::reliable;
  History history = History::keep_last;
  std::int32_t depth = 1;  // keep_last only; >= 1
  Durability durability = Durability::volatile_data;
  // How long a reliable write may block on a full history (keep_all) before it fails.
  std::chrono::nanoseconds max_blocking_time = std::chrono::milliseconds(100);
  std::vector<std::string> partitions;  // empty: the default partition (or the participant's run, below)
  // A participant with a run id (ParticipantSettings::run_id) puts every endpoint without partitions of its
  // own into the run's partition, so two node sets on one domain never mix; an endpoint marked all_runs
  // stays in the default partition, seen by every run (NodeStatus: how runs find each other).
  bool all_runs = false;

  static QosProfile reliable(std::int32_t depth = 1);
  static QosProfile best_effort(std::int32_t depth = 1);
  // Reliable, every sample kept until delivered: lockstep traffic, recorder.
  static QosProfile keep_all();
  // Reliable, the last `depth` samples kept for retransmission, for a loop topic (states, commands,
  // estimates) that observers read too: a write never waits for a reader that lags or died. (Cyclone blocks
  // a reliable writer only while its unacknowledged bytes exceed the high-water mark, 30 kB at first by
  // default; a keep-all history lets a dead reader's unacknowledged samples grow past it, keep-last bounds
  // them.) A live reader loses a sample only when it falls `depth` samples behind and the sample was lost
  // on the way. Nodes take the depth their domain allows: Participant::never_blocking().
  static QosProfile never_blocking(std::int32_t depth = 64);
  // Reliable, transient-local, last `depth` samples per instance delivered to late joiners: status/config.
  static QosProfile latched(std::int32_t depth = 1);
  // Latched with a history: a node's status log (the controller's verdicts and events, the plant's status).
  // A reader that matches late, as a recorder may while the node announces itself, still gets the statuses
  // written before it matched (the last `depth`), so a run's recording holds them from the first.
  static QosProfile status_log(std::int32_t depth = 64) { return latched(depth); }

  QosProfile in_partitions(std::vector<std::string> names) const;
  QosProfile across_runs() const;
};

}  // namespace ntvarm::transport
