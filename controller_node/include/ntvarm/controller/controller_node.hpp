// The controller process on the DDS bus: hosts a ControllerHost for one robot, answers every JointState of
// that robot at once with a JointCommand for the same step, and handles switches and parameter estimates.
//
// Topics: reads ntvarm/joint_state (keep-all), ntvarm/controller_select, ntvarm/parameter_estimate,
// ntvarm/node_status (the plant's FINISHED ends the run); writes ntvarm/joint_command (keep-all),
// ntvarm/shadow_command (JointCommand, controller = the shadow's name), ntvarm/controller_status (latched,
// on change and every status_every steps), ntvarm/node_status (latched: READY, RUNNING, FINISHED).
// Lockstep estimates: with estimate_every = E > 0 the estimator stamps its estimates at steps E, 2E, ...;
// before computing step k the node waits (up to estimate_timeout of wall time) for the newest stamp k_e
// with k_e + L <= k, so a run does not depend on how fast the estimator is. After a timeout it goes on
// with the estimate it has, flags the command stale and logs it.
// Scheduled switches of the configuration are requested when their step comes (request id 0).
// The node follows the first writer of its robot's states and ignores (counts) states of any other.
// Nothing that arrives makes it stop: a state of the wrong size or not finite is counted and answered with
// the hold torque; a duplicate or old step is counted and ignored.
#pragma once

#include <cstdint>
#include <string>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/model/model.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/published_counts.hpp"
#include "ntvarm/transport/topic_remap.hpp"

namespace ntvarm::controller {

struct NodeOptions {
  Model model;
  NodeConfig config;
  std::uint32_t robot_id = 0;
  std::uint32_t domain_id = 0;
  bool loopback = true;
  transport::TopicRemap topic_remap;           // --remap FROM=TO rules applied to every topic the node makes
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  std::string node_name = "controller";        // also the commands' source (at most 31 characters)
  bool lockstep = true;                        // wait for estimates (see above)
  double estimate_timeout = 0.1;               // s of wall time per awaited estimate
  double duration = 0.0;                       // stop after the state with sim_time >= duration (0: no limit)
  double start_timeout = 30.0;          // s to wait for the plant's state writer (then keep waiting quietly)
  int status_every = 100;               // steps between periodic ControllerStatus samples
  bool allow_test_controllers = false;  // nan_after
  std::string command_log;              // CSV of step, sim_time, controller, flags, tau... (empty: none)
  // The active controller's adaptive state (Controller::adaptive_state) as one number per line: loaded
  // before the first step, saved at the end ("training", Section 5.3). Empty: neither.
  std::string load_state;
  std::string save_state;
};

struct NodeSummary {
  std::uint64_t states = 0, commands = 0, shadow_commands = 0;
  std::uint64_t failed_writes = 0;  // samples a writer could not write (a reader's history stayed full)
  std::uint64_t receive_thread_states = 0;  // realtime: states answered in DDS's receive thread
  std::uint64_t bad_states = 0, duplicate_states = 0, other_robot_states = 0, foreign_states = 0;
  std::uint64_t selects = 0, estimates = 0, estimate_timeouts = 0;
  std::uint32_t switch_count = 0;
  bool fallback_active = false;
  std::string active;
  std::string last_event;
  transport::PublishedCounts published;  // samples written per topic
  // The scheduling granted (set by the program, which asks for it before the node starts).
  int fifo_priority = 0;  // 0: time-shared
  int cpu = -1;           // -1: not bound
  bool memory_locked = false;
  std::string to_json() const;
};

/// Runs until SIGINT/SIGTERM, the plant's FINISHED, or the duration. Throws on set-up errors (bad
/// configuration, DDS).
NodeSummary run_controller_node(const NodeOptions& options);

}  // namespace ntvarm::controller
