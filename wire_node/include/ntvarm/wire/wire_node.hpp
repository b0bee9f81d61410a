// The wire node: relays chosen topics between the plant side (default names) and the nodes behind the wire
// (prefix + name), impairing the loop's traffic, and reporting what it did.
//
// Topics of its own: reads ntvarm/wire_control (WireControl: run-time changes) and ntvarm/node_status (a
// plant's FINISHED ends a run without a duration); writes ntvarm/wire_status (WireStatus per relay, latched:
// on every change, lockstep every status_every inputs, realtime every status_period s, and at the end) and
// ntvarm/node_status (role "wire": READY while it waits for the far side, RUNNING once the plant side is
// open, FINISHED).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/transport/participant.hpp"
#include "ntvarm/wire/relay.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::wire {

struct WireNodeOptions {
  WireConfig config;  // resolved
  std::uint32_t domain_id = 0;
  bool loopback = true;
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  std::string summary_path;                    // write the summary JSON here as well (empty: stdout only)
  bool restarted = false;  // started again by the launcher (--restart): observers are not required
};

struct RelayReport {
  RelaySpec spec;
  std::string input_topic, output_topic;
  RelayStatus status;
};

struct WireSummary {
  std::string node;
  Mode mode = Mode::lockstep;
  std::uint64_t seed = 0;
  double dt = 0.0;
  double wall_time_s = 0.0;
  bool far_side_ready = false;  // every required relay saw the far side before the plant side opened
  // Rounds of the relaying loop: about one per input (several inputs can share one), plus one per 100 ms
  // idle. Far more means the loop spins instead of waiting.
  std::uint64_t wakeups = 0;
  std::vector<RelayReport> relays;
  transport::PublishedCounts published;  // samples written per topic (relay outputs and status)
  int fifo_priority = 0;                 // realtime: the SCHED_FIFO priority granted (0: time-shared)

  /// {"node", "mode", "seed", "dt", "wall_time_s", "far_side_ready", "wakeups", "fifo_priority", "relays":
  /// [{"topic", "direction",
  ///  "type", "input", "output", "counts": {received, forwarded, dropped, duplicated, reordered, delayed,
  ///  noised, rate_limited, held, superseded, ignored, pending}, "impairments": "key=value,...",
  ///  "changes", "last_change"}], "published": {"topic": count}}
  std::string to_json() const;
};

/// Runs until the duration passed, a plant reported FINISHED (then a short grace for the samples still on
/// the way), or SIGINT/SIGTERM. Throws on set-up errors (DDS, configuration).
WireSummary run_wire_node(const WireNodeOptions& options);

}  // namespace ntvarm::wire
