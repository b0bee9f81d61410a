// The controller node's configuration file (YAML) and the trajectory profiles it names.
//
//   controllers:                 # required, at least one
//     - name: pd                 # unique, 1..31 characters
//       type: pd_gravity         # see node_controllers.hpp
//       params: {kp: 400, kv: [40, 40]}   # number or list of numbers per key
//   active: pd                   # default: the first controller
//   shadow: [adaptive]           # default: none
//   blend_steps: 200             # default 0
//   hold: {kp: 400, kv: 40}      # parameters of the fallback (optional)
//   trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}   # one profile for every joint, or
//   trajectory: {joints: [{type: cosine, frequency: 2}, {type: hold, value: 0}]}   # one per joint
//   estimate_latency_steps: 1    # L: an estimate stamped k_e is used from step k_e + L on (default 1)
//   estimate_every: 10           # the estimator's period in steps (0: no estimator, do not wait; default 0)
//   switches:                    # scheduled switches (a scenario), each as a ControllerSelect would ask
//     - {controller: adaptive, at_step: 1000, blend_steps: 200}
//     - {to: ct, at: 3.0, blend: 50}   # the same by simulated time [s] (the first state at or after it)
//   takeover_blend_steps: 100    # a node that starts while the plant holds (STATE_HOLD_ACTIVE: it was
//                                # restarted) blends from the plant's hold torque to its law over this many
//                                # steps (0: takes over at once; default 100)
//   takeover_hold_mode: gravity  # the plant's hold law, to compute the torque it applies: gravity (G(q) -
//   takeover_hold_damping: 5     # damping qd of the nominal model, the plant's default) or zero
//   save_state_every: 0          # steps between saves of the active law's adaptive state to the node's
//                                # --save-state file (0: only at the end), so a restarted node can resume it
//
// Profiles and their keys (defaults in brackets): cosine q = offset + amplitude (1 - cos(f pi t))
// {frequency [1], amplitude [1], offset [0]}; sine q = offset + amplitude sin(2 pi f t) {frequency [1],
// amplitude [1], offset [1]}; step {from [0], to [1], time [0], smoothing [0]}; minimum_jerk {from [0],
// to [1], start [0], duration [1]}; hold {value [0]}.
//
// Any unknown key, wrong type or bad value -> ConfigError whose message starts with "file:line: key:".
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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

struct NodeConfig {
  HostConfig host;
  /// One profile for every joint, or one per joint. Default: the thesis's 1 - cos(pi t) (Section 5.3).
  std::vector<JointProfile> trajectory{CosineProfile{}};
  std::uint64_t estimate_every = 0;
  std::vector<ScheduledSwitch> switches;  // in at_step order
  TakeoverConfig takeover;
  std::uint64_t save_state_every = 0;
};

/// Throws ConfigError ("path:line: key: what") for a malformed file, and for a file it cannot read.
NodeConfig load_node_config(const std::string& path);
/// The same from text; `source` names it in messages.
NodeConfig parse_node_config(const std::string& yaml_text, const std::string& source);
/// The same from an already parsed mapping, e.g. the `controller:` section of a scenario file: messages name
/// `source` and the node's line in it, with `key_prefix` before the key path.
NodeConfig parse_node_config(const YAML::Node& root, const std::string& source,
                             const std::string& key_prefix);

/// A profile from its type name and key values (missing keys take the defaults above); throws
/// std::invalid_argument naming an unknown type or key, or a bad value.
JointProfile make_profile(const std::string& type, const std::map<std::string, double>& values);

/// The trajectory of a robot with `dof` joints; throws std::invalid_argument when the number of profiles is
/// neither 1 nor dof.
JointwiseTrajectory make_trajectory(const std::vector<JointProfile>& profiles, std::size_t dof);

}  // namespace ntvarm::controller
