// The controller node's configuration file (YAML) and the trajectory profiles it names. Its keys are declared
// once, in NodeConfig::Serialize below: `ntv describe node controller` lists them with defaults and ranges,
// docs/scenarios.md has the table. For example:
//
//   controllers:
//     - name: pd
//       type: pd_gravity
//       params: {kp: 400, kv: [40, 40]}
//     - {name: adaptive, type: performance_adaptive, params: {alpha_m: [0.1, 100, 0.1]}}
//   active: pd
//   shadow: [adaptive]
//   blend_steps: 200
//   hold: {kp: 400, kv: 40}
//   trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
//   switches:
//     - {controller: adaptive, at_step: 1000, blend_steps: 200}
//
// A trajectory is one profile for every joint or {joints: [one per joint]}. Profiles and their keys
// (defaults in brackets): cosine q = offset + amplitude (1 - cos(f pi t)) {frequency [1], amplitude [1],
// offset [0]}; sine q = offset + amplitude sin(2 pi f t) {frequency [1], amplitude [1], offset [1]}; step
// {from [0], to [1], time [0], smoothing [0]}; minimum_jerk {from [0], to [1], start [0], duration [1]};
// hold {value [0]}.
//
// Any unknown key, wrong type or bad value -> ConfigError whose message starts with "file:line: key:".
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/controller/controller_host.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/trajectory/joint_profiles.hpp"
#include "ntvarm/trajectory/trajectory.hpp"

namespace ntvarm::controller {

using ConfigError = YamlError;

struct ScheduledSwitch {
  std::string controller;
  std::uint64_t at_step = 0;
  std::optional<double> at_time;  // `at` [s of simulated time]: at the first state at or after it
  std::uint32_t blend_steps = 0;
};

/// How a node that starts while the plant holds takes over (see takeover_* above).
struct TakeoverConfig {
  std::uint32_t blend_steps = 100;
  std::string hold_mode = "gravity";  // the plant's --hold-mode
  double hold_damping = 5.0;          // the plant's --hold-damping [N m s/rad]
};

/// What the launcher fills in when it writes the node's file (a scenario's `controller:` section does not
/// give these; the node's command-line options of the same meaning override them).
struct ControllerRunConfig {
  std::string robot = "thesis2link";
  std::uint32_t robot_id = 0;
  std::string mode = "lockstep";
  double duration = 0.0;
  std::string log_commands, save_state, load_state, summary;
  std::vector<std::string> state_writers, estimate_writers, command_readers;
  std::uint64_t estimate_give_up_after = 0;
  std::uint64_t realtime_priority = 0;
  std::int64_t realtime_cpu = -1;
  std::vector<std::string> observers;
  std::uint64_t estimator_stop_step = 0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(robot).doc("built-in robot name or URDF path (launcher)"));
    a->Visit(NTVARM_FIELD(robot_id).doc("robot id (the DDS key of its samples) (launcher)"));
    a->Visit(NTVARM_FIELD(mode)
                 .doc("lockstep (wait for estimates) or realtime (launcher)")
                 .choices({"lockstep", "realtime"}));
    a->Visit(NTVARM_FIELD(duration)
                 .doc("stop after the state at this simulated time; 0: no limit (launcher)")
                 .unit("s")
                 .non_negative());
    a->Visit(NTVARM_FIELD(log_commands)
                 .doc("CSV of (step, sim_time, controller, flags, tau) (empty: none) (launcher)"));
    a->Visit(NTVARM_FIELD(save_state)
                 .doc("save the active controller's adaptive state here at the end (launcher)"));
    a->Visit(NTVARM_FIELD(load_state)
                 .doc("start the active controller from this saved adaptive state (launcher)"));
    a->Visit(NTVARM_FIELD(summary).doc("write the summary JSON here (empty: printed only) (launcher)"));
    a->Visit(NTVARM_FIELD(state_writers)
                 .doc("take states only from these nodes (by name; empty: any) (launcher)"));
    a->Visit(NTVARM_FIELD(estimate_writers)
                 .doc("take estimates only from these nodes (by name; empty: any) (launcher)"));
    a->Visit(
        NTVARM_FIELD(command_readers)
            .doc("before the first command, wait for the command readers of these nodes (by name; empty: "
                 "the reader of the node whose state it answers) (launcher)"));
    a->Visit(
        NTVARM_FIELD(estimate_give_up_after)
            .doc("lockstep: go on without a late estimate, and stop waiting after this many in a row (0: "
                 "never; the run is then timing-dependent) (launcher)"));
    a->Visit(
        NTVARM_FIELD(realtime_priority)
            .doc("SCHED_FIFO priority of the node's threads, with memory locked; 0: time-shared (launcher)")
            .max(99));
    a->Visit(
        NTVARM_FIELD(realtime_cpu).doc("bind the node's threads to this CPU; -1: any (launcher)").min(-1));
    a->Visit(NTVARM_FIELD(observers).doc(
        "nodes (NAME or NAME@TOPIC_REGEX) that must get whole what this node writes: READY "
        "waits for their readers on each writer (launcher: the recorder)"));
    a->Visit(
        NTVARM_FIELD(estimator_stop_step)
            .doc("lockstep: the estimator is stopped for good before this step (a scenario fault); an "
                 "estimate that would apply from it on (stamp + estimate_latency_steps >= it) is neither "
                 "awaited nor applied; 0: never (launcher)")
            .unit("steps"));
  }
};

struct NodeConfig {
  HostConfig host;
  /// One profile for every joint, or one per joint. Default: the thesis's 1 - cos(pi t) (Section 5.3).
  std::vector<JointProfile> trajectory{CosineProfile{}};
  std::uint64_t estimate_every = 0;
  std::vector<ScheduledSwitch> switches;  // in at_step order
  TakeoverConfig takeover;
  std::uint64_t save_state_every = 0;
  std::uint64_t status_every = 100;
  std::uint64_t max_step_gap = 100000;
  double estimate_timeout = 0.1;
  double estimate_wait_limit = 60.0;
  ControllerRunConfig run;

  /// The declaration of the file; `controllers`, `hold`, `trajectory` and `switches` (typed lists and
  /// variants) are parsed by parse_node_config itself.
  template <class Archive>
  void Serialize(Archive* a) {
    config::External controllers{"list of {name, type, params}", "required"};
    config::External hold{"mapping (hold's parameters)", "{}"};
    config::External profile{"profile, or {joints: [profiles]}", "{type: cosine}"};
    config::External scheduled{"list of {controller, at_step, blend_steps}", "[]"};
    a->Visit(config::field("controllers", &controllers)
                 .doc("the hosted controllers; name defaults to the type; `ntv describe controllers`")
                 .required());
    a->Visit(
        config::field("active", &host.active).doc("the controller driving at the start; empty: the first"));
    a->Visit(config::field("shadow", &host.shadow).doc("controllers run every step while not active"));
    a->Visit(config::field("blend_steps", &host.blend_steps)
                 .doc("default blend of a switch")
                 .unit("steps")
                 .max(1e6));
    a->Visit(config::field("hold", &hold).doc("parameters of the fallback hold controller"));
    a->Visit(config::field("trajectory", &profile)
                 .doc("cosine, sine, step, minimum_jerk or hold, for every joint or one per joint"));
    a->Visit(config::field("estimate_latency_steps", &host.estimate_latency_steps)
                 .doc("L: an estimate stamped k_e is used from step k_e + L on")
                 .unit("steps"));
    a->Visit(config::field("estimate_every", &estimate_every)
                 .doc("the estimator's period (0: no estimator, do not wait)")
                 .unit("steps"));
    a->Visit(config::field("switches", &scheduled).doc("scheduled switches, in increasing at_step order"));
    a->Visit(config::field("takeover_blend_steps", &takeover.blend_steps)
                 .doc("blend from the plant's hold torque when the node starts while the plant holds")
                 .unit("steps")
                 .max(1e6));
    a->Visit(config::field("takeover_hold_mode", &takeover.hold_mode)
                 .doc("the plant's hold law (the launcher passes the plant's)")
                 .choices({"gravity", "zero"}));
    a->Visit(config::field("takeover_hold_damping", &takeover.hold_damping)
                 .doc("the plant's hold damping")
                 .unit("N m s/rad")
                 .non_negative());
    a->Visit(config::field("save_state_every", &save_state_every)
                 .doc("steps between saves of the adaptive state (0: only at the end)")
                 .unit("steps"));
    a->Visit(NTVARM_FIELD(status_every).doc("steps between periodic status samples").unit("steps").min(1));
    a->Visit(NTVARM_FIELD(max_step_gap)
                 .doc("drop a state or estimate whose step lies further beyond the last state's")
                 .unit("steps")
                 .min(1));
    a->Visit(NTVARM_FIELD(estimate_timeout)
                 .doc("wall time to wait for one awaited estimate before saying so (and, with "
                      "estimate_give_up_after, going on without it)")
                 .unit("s")
                 .positive());
    a->Visit(NTVARM_FIELD(estimate_wait_limit)
                 .doc("lockstep: fail the run when an awaited estimate has not come after this long")
                 .unit("s")
                 .positive());
    run.Serialize(a);
  }
};

/// Throws ConfigError ("path:line: key: what") for a malformed file, and for a file it cannot read.
NodeConfig load_node_config(const std::string& path);
/// The same from text; `source` names it in messages.
NodeConfig parse_node_config(const std::string& yaml_text, const std::string& source);
/// The same from an already parsed mapping, e.g. the `controller:` section of a scenario file: messages name
/// `source` and the node's line in it, with `key_prefix` before the key path. Each controller's type and
/// parameters are checked against `registry` (null: node_controller_registry(true)).
NodeConfig parse_node_config(const YAML::Node& root, const std::string& source, const std::string& key_prefix,
                             const ControllerRegistry* registry = nullptr);

/// A profile from its type name and key values (missing keys take the defaults above); throws
/// std::invalid_argument naming an unknown type or key, or a bad value.
JointProfile make_profile(const std::string& type, const std::map<std::string, double>& values);

/// The trajectory of a robot with `dof` joints; throws std::invalid_argument when the number of profiles is
/// neither 1 nor dof.
JointwiseTrajectory make_trajectory(const std::vector<JointProfile>& profiles, std::size_t dof);

}  // namespace ntvarm::controller
