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
#include "ntvarm/plant/plant_summary.hpp"
#include "ntvarm/plant/safe_hold.hpp"
#include "ntvarm/plant/step_pause.hpp"
#include "ntvarm/transport/participant.hpp"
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
  // Lockstep: a step's command not there after lockstep_timeout is waited for on while its source lives
  // (CommandSourceWatch); after lockstep_wait_limit in all, or once the source is gone, the run fails.
  double lockstep_timeout = 0.2;      // s of wall time
  double lockstep_wait_limit = 90.0;  // s of wall time for one step
  double start_timeout = 30.0;        // s to wait for the peers before step 0
  // Before step 0, by identity (node names): the peers whose NodeStatus must say READY in this run, the
  // nodes whose state readers the state writer must have matched, and those whose command writers the
  // command reader must have matched (both checked on this side: see PeerMatches). All three are required
  // (check_loop_peers): there is no count-based start.
  std::vector<std::string> peers, state_readers, command_writers;
  // Named observers, "NAME" or "NAME@TOPIC_REGEX" (node::Observer): READY waits, up to start_timeout, until
  // the state, status and node-status writers matched a reader of every observer that reads their topic,
  // so the run's recorder gets them whole; else the plant fails naming who is missing on which topic.
  std::vector<std::string> observers;
  int status_every = 100;  // steps between PlantStatus samples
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
  std::vector<StepPause> pauses;  // lockstep: in increasing step order (step_pause.hpp)
  std::string summary_path;       // write the run summary (JSON) here as well as to the log
  std::string log_path;           // CSV of every step: step, t, q, qd (measured), q_true, qd_true, tau, hold
};

/// Throws std::invalid_argument, naming the flags and config fields, unless the loop's peers are named
/// (peers, state_readers, command_writers): the plant waits for those nodes by identity before step 0.
void check_loop_peers(const PlantOptions& options);

/// Runs the plant until the duration is over or a SIM_STOP arrives. Throws on set-up errors (bad model, DDS,
/// peers not named); nothing that arrives on the wire makes it throw.
PlantSummary run_plant(const PlantOptions& options);

}  // namespace ntvarm::plant
