// The controller process on the DDS bus: hosts a ControllerHost for one robot, answers every JointState of
// that robot at once with a JointCommand for the same step, and handles switches and parameter estimates.
//
// Topics: reads ntvarm/joint_state (keep-all), ntvarm/controller_select, ntvarm/parameter_estimate,
// ntvarm/node_status (the plant's FINISHED ends the run); writes ntvarm/joint_command (keep-all),
// ntvarm/shadow_command (JointCommand, controller = the shadow's name), ntvarm/controller_status (latched,
// on change and every status_every steps), ntvarm/node_status (latched: READY, RUNNING, FINISHED).
// Lockstep estimates: with estimate_every = E > 0 the estimator stamps its estimates at steps E, 2E, ...;
// before computing step k the node waits for the newest stamp k_e with k_e + L <= k, so a run does not
// depend on how fast the estimator is: it says so every estimate_timeout and fails the run after
// estimate_wait_limit. Only an estimator that announced its end or failure (NodeStatus) is not waited for;
// the commands are then flagged stale and the summary says the run was timing-dependent. An estimator the
// launcher stops for good at a fault step (controller.yaml estimator_stop_step) is not waited for from that
// step on, and no estimate that would apply from there is used: the run goes on at exactly that step.
// Realtime: it never waits; each step uses the newest estimate that has arrived, and the summary marks the
// run timing-dependent.
// Requests (ControllerSelect) are idempotent by request id: the first copy is acted on, every repeat is
// answered with the first verdict. Scheduled switches of the configuration (at_step, or at: a simulated
// time) go through the same path with ids of their own, at exactly their step.
// The node takes states and estimates only from the writers its options name (state_writers,
// estimate_writers), follows the first such writer of its robot's states, and drops (counts per reason)
// samples of any other writer and samples whose step jumps by more than max_step_gap.
// Nothing that arrives makes it stop: a state of the wrong size or not finite is counted and answered with
// the hold torque; a duplicate or old step is counted and ignored.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/controller/python_controller_params.hpp"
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
  PythonLawFactory python_laws;         // builds controllers of type python (empty: they cannot run)
  std::string command_log;              // CSV of step, sim_time, controller, flags, tau... (empty: none)
  // The active controller's adaptive state (Controller::adaptive_state) as one number per line: loaded
  // before the first step, saved at the end ("training", Section 5.3). Empty: neither.
  std::string load_state;
  std::string save_state;
  // The peers, by the node names their participants announce (empty: any writer / any reader): states are
  // taken only from `state_writers`, estimates only from `estimate_writers`, and the first command waits
  // until a reader of each of `command_readers` is matched.
  std::vector<std::string> state_writers, estimate_writers, command_readers;
  // Named observers, "NAME" or "NAME@TOPIC_REGEX" (node::Observer): READY waits, up to start_timeout, until
  // each writer (commands, shadows, status, node status) matched a reader of every observer that reads its
  // topic, so the run's recorder gets them whole from the first; then the node fails naming who is missing.
  std::vector<std::string> observers;
  bool restarted = false;  // started again by the launcher (--restart): observers are not required
  // A state or estimate whose step lies more than this beyond the last state's is dropped (a corrupted or
  // forged step must not decide which later samples are taken).
  std::uint64_t max_step_gap = 100000;
  // Lockstep: how long to wait for an awaited estimate, with a progress message every estimate_timeout,
  // before the run fails (an estimate that does not come must not silently change the run).
  double estimate_wait_limit = 60.0;
  // Lockstep, opt-in: go on without an awaited estimate after estimate_timeout, and stop waiting for the
  // estimator after this many in a row (the run is then timing-dependent, and says so). 0: never.
  std::uint64_t estimate_give_up_after = 0;
};

struct NodeSummary {
  std::uint64_t states = 0, commands = 0, shadow_commands = 0;
  std::uint64_t failed_writes = 0;  // samples a writer could not write (a reader's history stayed full)
  std::uint64_t receive_thread_states = 0;  // states answered in DDS's receive thread
  std::uint64_t bad_states = 0, duplicate_states = 0, other_robot_states = 0, foreign_states = 0;
  std::uint64_t selects = 0, estimates = 0, estimate_timeouts = 0;
  std::uint64_t slow_estimates = 0;  // lockstep: awaited longer than estimate_timeout (waited, not skipped)
  std::uint64_t requests = 0, repeated_requests = 0;  // distinct request ids; copies answered again
  std::map<std::string, std::uint64_t> dropped;       // loop samples dropped, per reason
  // Something timing-dependent changed what was computed (an estimate used late or not at all); a lockstep
  // run with this false computed what its inputs determine.
  bool timing_dependent = false;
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
