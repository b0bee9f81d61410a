// A scenario: one run of the node set, described in YAML and checked in full before anything starts. Its top
// level is declared in scenario_settings.hpp and each node section by its node: `ntv describe scenario`,
// `ntv describe node NAME` and docs/scenarios.md list every key with its default, unit and range. An example:
//
//   name: slow_tracking
//   description: "Section 6.5.3, slow tracking"
//   robot: thesis2link             # built-in name or URDF path (relative to the scenario file), or
//                                  # {file, lock, chain} (docs/robots.md)
//   dt: 0.002                      # plant step [s]
//   duration: 10                   # simulated time [s]
//   mode: lockstep                 # lockstep | realtime (then scheduling: {priority, placement} may follow)
//   seed: 1                        # noise and wire seeds derive from it
//   transient: 2.0                 # the metrics skip t < transient [s]
//   plant:                         # all optional
//     q0: [0, 0]                   # initial positions [rad]
//     qd0: [0, 0]
//     torque_limit: 1000           # one value or one per joint [N m]
//     hold_after: 5                # periods without a valid command before the safe hold
//     hold_mode: gravity           # gravity | zero
//     noise: {type: uniform, q: 0.01, qd: 0.01}      # type none | uniform | gaussian
//     payload_changes: [{time: 5.0, link: 1, mass: 7.5}]
//     disturbances: [{start: 1.0, stop: 2.0, frequency: 0.0, amplitude: [1.0, 0.0]}]
//   controller:                    # the controller node's configuration (node_config.hpp)
//     controllers: [{name: adaptive, type: performance_adaptive, params: {alpha_m: 1, alpha_v: 1}}]
//     trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
//   estimator:                     # optional: runs estimator_node (estimator_config.hpp)
//     every: 10                    # steps between estimates
//     method: rls                  # rls | qr | gradient
//   recorder:                      # optional: records the run to recording.mcap
//     topics: "ntvarm/.*|wire/.*"  # regex of topic names
//     compression: zstd            # zstd | lz4 | none
//   viz:                           # optional: viz_node, the live view (Foxglove WebSocket + live page)
//     port: 8765                   # TCP port (0: any free one; the node prints the one it bound)
//     bind: 127.0.0.1              # address it listens on
//     tf_rate: 50                  # derived messages (frames, tracking error) per second, at most
//   wire:                          # optional: wire_node between the plant and the nodes behind it
//     relays:                      # wire_node's configuration (wire_config.hpp)
//       - {topic: ntvarm/joint_state, direction: state, impair: {delay: 2steps}}
//       - {topic: ntvarm/joint_command, direction: command}
//   supervise:                     # optional: the launcher restarts these nodes when they die
//     restart: [controller]        # node names: controller, estimator, recorder, wire (not the plant)
//     max_restarts: 3              # per node; one more death is the run's failure (default 3)
//     tolerate: [estimator]        # nodes whose death the run goes on without (summary.json "lost")
//   faults:                        # optional, for fault tests: signal a node at a simulated time
//     - {kill: controller, at: 2.0, signal: KILL}   # signal KILL (default), TERM or INT
//     - {kill: controller, at: 6.0, down: 0.01}     # restarted (supervise.restart) 0.01 s later (default 0)
//
// Lockstep: each fault lands at exactly its step, the plant paused there; realtime: once the launcher has
// seen the plant's time pass `at` (docs/faults.md).
//
// security: DIR (DDS Security for every node, made by `ntv security init DIR`) and initial_controller_state:
// FILE (an earlier run's controller_state.txt: "training", Section 5.3) are relative to the scenario file.
// Unknown keys, wrong types, values out of range and a missing robot file are ScenarioError
// "file:line: key: what".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/estimator/estimator_config.hpp"
#include "ntvarm/model/model.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/plant/plant_config.hpp"
#include "ntvarm/recorder/record_config.hpp"
#include "ntvarm/viz/viz_config.hpp"

namespace ntvarm::launch {

using ScenarioError = YamlError;

struct EstimatorSpec {
  estimator::EstimatorSettings settings;  // the section, as estimator_node's configuration declares it
};

using VizSpec = viz::VizSettings;  // the section, as viz_node's configuration declares it

struct WireSpec {
  YAML::Node config;  // passed to wire_node as its configuration file
};

struct SchedulingSpec {
  int priority = 70;                  // the loop's lowest SCHED_FIFO priority (the controller's)
  std::string placement = "one_cpu";  // a plan of realtime_placement
};

struct SuperviseSpec {
  std::vector<std::string> restart;   // node names
  std::uint64_t max_restarts = 3;     // per node
  std::vector<std::string> tolerate;  // node names the run goes on without
};

struct FaultSpec {
  std::string node;
  double at = 0.0;    // simulated time [s]; lockstep: exactly at step fault_step(at) (fault_steps.hpp)
  double down = 0.0;  // s of simulated time a supervised node stays dead before its restart
  int signal = 9;     // SIGKILL
  std::string signal_name = "KILL";
};

struct Scenario {
  std::string source;  // the file it came from ("<text>" when parsed from a string)
  std::string name;
  std::string description;
  std::string robot;  // built-in name, absolute URDF path, or robot specification (docs/robots.md)
  std::vector<std::string> robot_notes;  // what loading the robot ignored, reduced or warned about
  Model model;
  double dt = 0.002;
  double duration = 10.0;
  bool lockstep = true;
  std::optional<SchedulingSpec> scheduling;  // realtime only; none: the nodes' own defaults
  std::uint64_t seed = 1;
  std::optional<std::uint32_t> domain;
  bool loopback = true;
  int background_nice = 0;  // added to the launcher's nice for the estimator, the recorder and the viewer
  double transient = 0.0;
  std::string initial_controller_state;  // absolute path, empty: none
  std::string security_dir;              // absolute path of the DDS Security folder, empty: off
  plant::PlantSettings plant;            // the `plant:` section (plant_config.hpp)
  controller::NodeConfig controller;
  YAML::Node controller_yaml;  // the section as given, written to the run folder for controller_node
  std::optional<EstimatorSpec> estimator;
  std::optional<recorder::RecorderSettings> recorder;  // the `recorder:` section (record_config.hpp)
  std::optional<WireSpec> wire;
  std::optional<VizSpec> viz;
  SuperviseSpec supervise;        // restart empty: no supervision
  std::vector<FaultSpec> faults;  // in `at` order
  YAML::Node document;            // the whole scenario as given, for the run folder

  std::uint64_t steps() const;
};

/// Parses and checks a scenario; `base_dir` resolves relative robot paths.
Scenario parse_scenario(const YAML::Node& root, const std::string& source, const std::string& base_dir);
/// The same, with the controller types of `registry` (the default: node_controller_registry(false)).
Scenario parse_scenario(const YAML::Node& root, const std::string& source, const std::string& base_dir,
                        const ControllerRegistry& registry);
Scenario load_scenario(const std::string& path);

}  // namespace ntvarm::launch
