#include "ntvarm/launch/scenario_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "ntvarm/controller/adaptive_state_file.hpp"
#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/msg/messages.hpp"

namespace ntvarm::launch {
namespace {

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// The node a key names, or the nearest one given (the mapping itself when the key is absent).
YAML::Node at(const YAML::Node& map, const char* key) {
  if (map && map.IsMap() && map[key]) return map[key];
  return map;
}

void check_steps(const Scenario& s, const YAML::Node& root, const YamlFields& f, const ScenarioBounds& b) {
  if (s.dt > s.duration) {
    f.fail(
        at(root, "dt"), "dt",
        number(s.dt) + " s is longer than the duration (" + number(s.duration) + " s): the run has no step");
  }
  if (s.steps() < 1) f.fail(at(root, "duration"), "duration", "shorter than one step of dt");
  if (s.dt > b.max_dt) {
    f.fail(at(root, "dt"), "dt",
           number(s.dt) + " s is above " + number(b.max_dt) +
               " s: the plant integrates the arm at dt (semi-implicit Euler), held torques over longer steps "
               "are no longer a simulation of the arm");
  }
  if (!s.lockstep && s.dt < b.min_realtime_dt) {
    f.fail(at(root, "dt"), "dt",
           number(s.dt) + " s in realtime is below " + number(b.min_realtime_dt) +
               " s, shorter than the loop's round trip: every period would be missed");
  }
}

void check_robot(const Scenario& s, const YAML::Node& root, const YamlFields& f) {
  if (s.model.dof() == 0) f.fail(at(root, "robot"), "robot", "the robot has no moving joint");
  if (s.model.dof() > msg::kMaxJoints) {
    f.fail(at(root, "robot"), "robot",
           std::to_string(s.model.dof()) + " joints, the messages carry at most " +
               std::to_string(msg::kMaxJoints));
  }
}

void check_initial_state(const Scenario& s, const YAML::Node& root, const YamlFields& f,
                         const ScenarioBounds& b) {
  const YAML::Node plant = at(root, "plant");
  const auto within = [&](const Eigen::VectorXd& v, double bound, const char* key, const char* unit) {
    for (Eigen::Index j = 0; j < v.size(); ++j) {
      if (std::abs(v(j)) > bound)
        f.fail(at(plant, key), std::string("plant.") + key + "[" + std::to_string(j) + "]",
               number(v(j)) + " is beyond +-" + number(bound) + " " + unit);
    }
  };
  within(s.plant.q0, b.max_position, "q0", "rad");
  within(s.plant.qd0, b.max_velocity, "qd0", "rad/s");
}

// The reference the controller will track, at every step of the run (or as many points spread over it):
// finite and within the bounds, so a profile whose numbers are each finite but whose product is not (a
// frequency of 1e308) is refused here rather than turning the run's reference into NaN.
void check_reference(const Scenario& s, const YAML::Node& root, const YamlFields& f,
                     const ScenarioBounds& b) {
  const YAML::Node node = at(at(root, "controller"), "trajectory");
  JointwiseTrajectory reference = controller::make_trajectory(s.controller.trajectory, s.model.dof());
  const std::uint64_t steps = s.steps();
  const std::uint64_t points = std::min<std::uint64_t>(steps + 1, b.reference_samples);
  for (std::uint64_t i = 0; i < points; ++i) {
    const std::uint64_t k = points > 1 ? i * steps / (points - 1) : 0;
    const double t = static_cast<double>(k) * s.dt;
    const TrajectoryPoint p = reference.at(t);
    const auto bad = [&](const Eigen::VectorXd& v, double bound, const char* what, const char* unit) {
      for (Eigen::Index j = 0; j < v.size(); ++j) {
        if (!std::isfinite(v(j)) || std::abs(v(j)) > bound) {
          f.fail(node, "controller.trajectory",
                 std::string("the reference's ") + what + " of joint " + std::to_string(j + 1) +
                     " at t = " + number(t) + " s is " + number(v(j)) + " (finite and within +-" +
                     number(bound) + " " + unit + " expected)");
        }
      }
    };
    bad(p.q, b.max_position, "position", "rad");
    bad(p.qd, b.max_velocity, "velocity", "rad/s");
    bad(p.qdd, b.max_acceleration, "acceleration", "rad/s^2");
  }
}

void check_controller_names(const Scenario& s, const YAML::Node& root, const YamlFields& f) {
  const YAML::Node list = at(at(root, "controller"), "controllers");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < s.controller.host.controllers.size(); ++i) {
    const std::string& name = s.controller.host.controllers[i].name;
    if (!seen.insert(name).second) {
      const YAML::Node item = list.IsSequence() && i < list.size() ? list[i] : list;
      f.fail(at(item, "name"), "controller.controllers[" + std::to_string(i) + "].name",
             "duplicate controller name '" + name + "'");
    }
  }
}

void check_recorder(const Scenario& s, const YAML::Node& root, const YamlFields& f) {
  if (!s.recorder || s.recorder->topics.empty()) return;
  try {
    // The recorder's own matching (std::regex, ECMAScript, whole topic name).
    (void)std::regex(s.recorder->topics);
  } catch (const std::regex_error& e) {
    f.fail(at(at(root, "recorder"), "topics"), "recorder.topics",
           "invalid regular expression '" + s.recorder->topics + "': " + e.what());
  }
}

// The saved adaptive state of an earlier run (controller_state.txt): one finite number a line, as many as
// the active law's state has. Read as the controller node will read it and restored into the law.
void check_saved_state(const Scenario& s, const YAML::Node& root, const YamlFields& f) {
  if (s.initial_controller_state.empty()) return;
  const YAML::Node node = at(root, "initial_controller_state");
  const std::string& path = s.initial_controller_state;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    f.fail(node, "initial_controller_state", path + " is not a regular file");
  if (std::filesystem::file_size(path, ec) > (16u << 20))
    f.fail(node, "initial_controller_state", path + " is larger than 16 MiB: not a saved adaptive state");
  Eigen::VectorXd values;
  try {
    values = controller::read_adaptive_state(path);
  } catch (const std::invalid_argument& e) {
    f.fail(node, "initial_controller_state", e.what());
  }
  const auto& specs = s.controller.host.controllers;
  const auto active = std::find_if(specs.begin(), specs.end(), [&](const controller::ControllerSpec& c) {
    return c.name == s.controller.host.active;
  });
  if (active == specs.end()) return;  // refused by the parser already
  try {
    const auto law = controller::make_node_controller(active->type, s.model, active->params, false);
    const Eigen::Index expected = law->adaptive_state().size();
    if (expected == 0) {
      f.fail(node, "initial_controller_state",
             "the active controller '" + active->name + "' (" + active->type + ") has no adaptive state");
    }
    law->restore_adaptive_state(values);
  } catch (const YamlError&) {
    throw;
  } catch (const std::exception& e) {
    f.fail(node, "initial_controller_state",
           path + ": " + std::to_string(values.size()) + " values do not fit the active controller '" +
               active->name + "': " + e.what());
  }
}

}  // namespace

void check_scenario(const Scenario& s, const YAML::Node& root, const YamlFields& fields,
                    const ScenarioBounds& bounds) {
  check_steps(s, root, fields, bounds);
  check_robot(s, root, fields);
  check_initial_state(s, root, fields, bounds);
  check_controller_names(s, root, fields);
  check_reference(s, root, fields, bounds);
  check_recorder(s, root, fields);
  check_saved_state(s, root, fields);
}

}  // namespace ntvarm::launch
