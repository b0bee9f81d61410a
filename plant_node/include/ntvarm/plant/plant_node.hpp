// The plant process: a Bullet-simulated arm on the DDS bus. It publishes the joint state every step and
// applies the latest valid joint command, in lockstep (deterministic: it steps only once it holds the command
// for the current step) or in realtime (paced by the wall clock, zero-order hold on the latest command).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/model/model.hpp"
#include "ntvarm/plant/plant_events.hpp"
#include "ntvarm/plant/safe_hold.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/published_counts.hpp"
#include "ntvarm/transport/topic_remap.hpp"

namespace ntvarm::plant {

enum class ClockMode { lockstep, realtime };

ClockMode parse_clock_mode(const std::string& name);

struct PlantOptions {
  Model model;
  std::uint32_t robot_id = 0;
  std::uint32_t domain_id = 0;
  bool loopback = true;               // loopback-only Cyclone configuration
  transport::TopicRemap topic_remap;  // --remap FROM=TO rules applied to every topic the node makes
  std::string node_name = "plant";
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  ClockMode mode = ClockMode::lockstep;
  double dt = 1e-3;
  double duration = 10.0;        // simulated seconds
  Eigen::VectorXd q0, qd0;       // empty: zeros
  Eigen::VectorXd torque_limit;  // empty: the model's effort limits
  std::string source;            // accept commands only from this source (empty: any)
  // Rogue writer detection (with a selected source): a command writer is legitimate when its participant
  // announces itself (ParticipantSettings::node_name) as the selected source or as one of these relays
  // (the wire node passes the selected controller's commands on). Commands of any other writer are
  // rejected, counted and reported; it is logged once. Announcements are not authenticated: only DDS
  // Security (--security) stops a rogue that lies about its name.
  std::vector<std::string> command_relays = {"wire"};
  int hold_after = 20;  // consecutive periods without a valid command before the safe hold engages
  HoldMode hold_mode = HoldMode::gravity_damping;
  double hold_damping = 5.0;
  double lockstep_timeout = 0.2;  // s of wall time to wait for the command of one step in lockstep
  double start_timeout = 30.0;    // s to wait for a command writer before step 0
  int expect_controllers = 1;     // command writers to wait for before step 0
  double start_settle = 0.3;      // s to let discovery settle on the peers' side before step 0
  int status_every = 100;         // steps between PlantStatus samples
  // Realtime mode only: SCHED_FIFO priority for the node's threads (0: stay time-shared) and mlockall; each
  // is skipped quietly when the OS refuses it, and the summary says what was granted.
  int realtime_priority = 70;
  // Realtime: the SCHED_FIFO priority the node's stepping thread writes the state at (0: the node's), back
  // at the node's once the write returns. Below the wire's and the controller's, each of the state's
  // receivers preempts the write as soon as its own copy is sent, so the command comes back before the
  // observers' copies go out; DDS's threads, which take the commands, keep the node's priority.
  int state_write_priority = 0;
  bool lock_memory = true;
  int realtime_cpu = -1;  // >= 0: bind the node's threads to this CPU (realtime mode)
  PlantEvents events;
  std::string summary_path;  // write the run summary (JSON) here as well as to the log
  std::string log_path;      // CSV of every step: step, t, q, qd (measured), q_true, qd_true, tau, hold
};

struct PlantSummary {
  std::uint64_t steps = 0;
  double wall_time_s = 0.0;  // from step 0 to the end of the run
  std::uint64_t commands_applied = 0;
  std::uint64_t rejected[6] = {};  // by Verdict (index 0 unused)
  std::uint64_t late_commands = 0;
  std::uint64_t missed_periods = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t hold_engagements = 0;
  std::uint64_t saturated_commands = 0;
  std::uint64_t failed_writes =
      0;  // states and statuses a writer could not write (a reader's history stayed full)
  // State published -> the command answering it received by the plant.
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0;
  // Realtime mode: how much later than its slot on the wall-clock schedule each state was published.
  double state_lateness_p50_us = 0.0, state_lateness_p99_us = 0.0, state_lateness_max_us = 0.0;
  int fifo_priority = 0;                      // SCHED_FIFO priority the node ran at (0: time-shared)
  int state_write_priority = 0;               // ... and that it wrote the state at (realtime)
  std::uint64_t receive_thread_commands = 0;  // realtime: commands accepted in DDS's receive thread
  bool memory_locked = false;                 // mlockall granted
  int cpu = -1;                               // the CPU its threads were bound to (-1: any)
  std::uint64_t start_resends = 0;  // lockstep: extra copies of state 0 before a controller answered it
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

/// Runs the plant until the duration is over or a SIM_STOP arrives. Throws on set-up errors (bad model, DDS);
/// nothing that arrives on the wire makes it throw.
PlantSummary run_plant(const PlantOptions& options);

}  // namespace ntvarm::plant
