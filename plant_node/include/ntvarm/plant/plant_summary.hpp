// What a plant run did, for the log, the launcher and the benchmarks: counts of commands, misses and holds,
// latencies, what the OS granted, the hold episodes and the realtime miss windows.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ntvarm/transport/published_counts.hpp"

namespace ntvarm::plant {

struct PlantSummary {
  std::uint64_t steps = 0;
  double wall_time_s = 0.0;  // from step 0 to the end of the run
  std::uint64_t commands_applied = 0;
  std::uint64_t rejected[6] = {};  // by Verdict (index 0 unused)
  std::uint64_t late_commands = 0;
  std::uint64_t missed_periods = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t hold_engagements = 0;
  // The step after which the simulated arm's state was no longer finite; the run stopped there.
  std::optional<std::uint64_t> diverged_at_step;
  std::uint64_t saturated_commands = 0;
  std::uint64_t failed_writes =
      0;  // states and statuses a writer could not write (a reader's history stayed full)
  // State published -> the command answering it received by the plant.
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0;
  // Realtime mode: how much later than its slot on the wall-clock schedule each state was published.
  double state_lateness_p50_us = 0.0, state_lateness_p99_us = 0.0, state_lateness_max_us = 0.0;
  int fifo_priority = 0;                      // SCHED_FIFO priority the node ran at (0: time-shared)
  int state_write_priority = 0;               // ... and that it wrote the state at (realtime)
  std::uint64_t receive_thread_commands = 0;  // commands accepted in DDS's receive thread
  // Realtime: periods whose own command had not been taken when they ended (it came later, or never). Only
  // such a command can be taken by the stepping thread instead of the receive thread.
  std::uint64_t answers_after_period_end = 0;
  bool memory_locked = false;       // mlockall granted
  int cpu = -1;                     // the CPU its threads were bound to (-1: any)
  std::uint64_t start_resends = 0;  // lockstep: extra copies of state 0 before a controller answered it
  // SimControl requests acted on (distinct ids) and the repeated copies only answered.
  std::uint64_t sim_requests = 0, repeated_sim_requests = 0;
  // Lockstep: the configured pauses taken (step_pause.hpp), and those after which a restarted node's
  // endpoints did not match within the start timeout (the run went on without it: not a clean run).
  std::uint64_t step_pauses = 0, rejoin_timeouts = 0;
  // Lockstep: steps whose command came later than lockstep_timeout while its source lived (waited for, not
  // skipped), the longest such wait, and why the run failed when a command did not come (its source gone,
  // or lockstep_wait_limit passed; empty: it did not).
  std::uint64_t long_waits = 0;
  double longest_wait_s = 0.0;
  std::string lockstep_failure;
  // Rogue publishers of commands (see PlantOptions::command_relays): writers not from an expected node, or
  // that sent commands of a source other than the selected one; and the commands they sent that way.
  std::uint64_t rogue_writers = 0, rogue_commands = 0;
  Eigen::VectorXd final_q, final_qd;
  // Each safe-hold episode: the last step answered by a valid command before it, the step it engaged at, and
  // the step it was released at (0 if still engaged at the end).
  struct HoldEpisode {
    std::uint64_t last_commanded_step = 0, engaged_step = 0, released_step = 0;
  };
  std::vector<HoldEpisode> hold_episodes;
  // Realtime: the wall-clock window (CLOCK_REALTIME ns) of each deadline miss (from the slot to the late
  // state) and of each missed period (from the state to the period's end without its command), the first
  // kMaxListedMisses of each, so that a benchmark can tell those during a stall of the machine from the
  // node set's own.
  struct MissWindow {
    std::uint64_t step = 0;
    std::int64_t from_ns = 0, to_ns = 0;
  };
  static constexpr std::size_t kMaxListedMisses = 1000;
  std::vector<MissWindow> deadline_miss_windows, missed_period_windows;
  transport::PublishedCounts published;  // samples written per topic
  std::string to_json() const;
};

}  // namespace ntvarm::plant
