// The estimator process on the DDS bus: pairs each JointState with the JointCommand of the selected source
// for the same step (the torque the plant applied), feeds a SelfTuningEstimator (7.56-7.66) with every pair,
// and every `every` steps publishes a ParameterEstimate stamped with that step: it used the pairs up to and
// including it. Stamps are the multiples of `every` (a stamp whose own pair is missing is still published,
// with the data before it), which is what a lockstep controller waits for, so the step at which an estimate
// is applied does not depend on how fast this node runs.
//
// Topics: reads ntvarm/joint_state and ntvarm/joint_command (keep-all), ntvarm/node_status (the plant's
// FINISHED ends the run); writes ntvarm/parameter_estimate (keep-all) and ntvarm/node_status (latched:
// READY, RUNNING, FINISHED).
// An estimate is valid once the warm-up is over and the data excite every selected parameter (rank = p);
// before that it is published with valid = false (a lockstep controller counts it as arrived, unused).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ntvarm/model/model.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/published_counts.hpp"
#include "ntvarm/transport/topic_remap.hpp"

namespace ntvarm::estimator {

struct NodeOptions {
  Model model;
  std::uint32_t robot_id = 0;
  std::uint32_t domain_id = 0;
  bool loopback = true;
  transport::TopicRemap topic_remap;           // --remap FROM=TO rules applied to every topic the node makes
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  std::string node_name = "estimator";         // at most 31 characters; also ParameterEstimate.estimator
  std::string source = "controller";           // the command source the plant applies
  double dt = 1e-3;                            // plant step [s]
  double sigma = 10.0;                         // filter pole [1/s]
  std::string method = "rls";                  // rls, qr or gradient
  // Per-step forgetting factor; the estimator updates once every `every` steps with lambda^every.
  double lambda = 0.999;
  bool directional = true;  // rls: directional forgetting (no wind-up without excitation)
  // rls directional: eigenvalue of the recent excitation E (memory 100 updates) that counts as excited.
  // With 0.01 rad/(rad/s) of measurement noise on thesis2link at rest, 1.0 (the core default) lets noise
  // count as excitation: the estimate drifts and link 2 leaves its set point by 0.87 rad after 10 s; 100
  // keeps it within 1.3e-3 rad.
  double excitation_threshold = 100.0;
  double gradient_gain = 1.0;       // gradient: Gamma
  std::vector<int> unknown_links;   // empty: the last link
  bool planar = true;               // [Izz, m, mcx, mcy] per unknown link instead of all 10
  bool projection = false;          // physical-consistency projection after each update
  bool initial_from_model = false;  // start at the model's values instead of 0
  std::uint64_t every = 10;         // steps between estimates (>= 1)
  std::size_t warmup_samples = 0;   // first samples only fill the filters
  double duration =
      0.0;  // stop after the pair of the last step the plant applies (sim_time + dt >= duration; 0: no limit)
  // Read states and commands best-effort instead of reliable keep-all. A reliable reader that dies
  // unannounced (SIGKILL) stays matched until its lease expires, and the lockstep writers' histories fill
  // with samples it never acknowledges: the plant's state write then times out and the plant stops. A
  // best-effort reader costs the writers nothing, but a sample lost on the way is skipped (counted as
  // missing) and the run is no longer bit-for-bit repeatable.
  bool best_effort_inputs = false;
  std::string log_path;  // CSV of every published estimate (empty: none)
  // The peers, by the node names their participants announce (empty: any writer): states only from
  // `state_writers`, commands only from `command_writers` (besides their source field).
  std::vector<std::string> state_writers, command_writers;
  // Before the first estimate, wait (up to start_timeout) for the estimate readers of these nodes: an
  // estimate lost to a reader that matched late would leave a lockstep controller waiting for it.
  std::vector<std::string> estimate_readers;
  // Named observers, "NAME" or "NAME@TOPIC_REGEX" (node::Observer): READY waits, up to start_timeout, until
  // the estimate and node-status writers matched a reader of every observer that reads their topic, so the
  // run's recorder gets every estimate; else the node fails naming who is missing on which topic.
  std::vector<std::string> observers;
  bool restarted = false;  // started again by the launcher (--restart): observers are not required
  double start_timeout = 30.0;
  // A state or command whose step lies more than this beyond the last pair's is dropped: a corrupted or
  // forged step must neither skip the steps before it nor make the node publish an estimate per step up to
  // it.
  std::uint64_t max_step_gap = 100000;
};

struct NodeSummary {
  std::uint64_t states = 0, commands = 0, pairs = 0, other_source_commands = 0;
  std::uint64_t duplicates = 0, old = 0, bad_size = 0, not_finite = 0, missing = 0;
  std::uint64_t estimates = 0, valid_estimates = 0, rejected_samples = 0;
  std::map<std::string, std::uint64_t> dropped;  // input samples dropped before pairing, per reason
  std::uint64_t failed_writes = 0;  // samples a writer could not write (a reader's history stayed full)
  std::uint64_t first_step = 0, last_step = 0;
  transport::PublishedCounts published;  // samples written per topic
  std::string to_json() const;
};

/// Runs until SIGINT/SIGTERM, the plant's FINISHED or the duration. Throws std::invalid_argument for bad
/// options, DdsError for DDS set-up failures.
NodeSummary run_estimator_node(const NodeOptions& options);

}  // namespace ntvarm::estimator
