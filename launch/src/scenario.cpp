#include "ntvarm/launch/scenario.hpp"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/launch/placement.hpp"
#include "ntvarm/launch/scenario_checks.hpp"
#include "ntvarm/launch/scenario_settings.hpp"
#include "ntvarm/node/config_archives.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;

// A robot name or file (relative to the scenario's folder) as an absolute path or name.
std::string resolve_robot_file(const YamlFields& f, const YAML::Node& node, const std::string& robot,
                               const std::string& base_dir) {
  const auto names = robot_names();
  if (std::find(names.begin(), names.end(), robot) != names.end()) return robot;
  fs::path path(robot);
  if (path.is_relative()) path = fs::path(base_dir) / path;
  // The error_code forms: a name the file system refuses (too long, say) is a refusal, not an exception.
  std::error_code ec;
  if (!fs::exists(path, ec))
    f.fail(node, "robot", "no built-in robot of that name and no file " + path.string());
  if (!fs::is_regular_file(path, ec)) f.fail(node, "robot", path.string() + " is not a regular file");
  return fs::absolute(path, ec).lexically_normal().string();
}

// `robot:` is a name or file, or a robot specification {file, lock, chain, strict} (docs/robots.md), which
// the nodes receive as one flow-style YAML string.
std::string resolve_robot(const YamlFields& f, const YAML::Node& node, const std::string& base_dir,
                          Model& model, std::vector<std::string>& notes) {
  std::string robot;
  if (node.IsMap()) {
    f.only_keys(node, "robot", {"file", "lock", "chain", "strict"});
    YAML::Node spec = YAML::Clone(node);
    spec["file"] = resolve_robot_file(f, f.required(node, "robot", "file"),
                                      f.text(f.required(node, "robot", "file"), "robot.file"), base_dir);
    // A parsed block mapping keeps its block style through the emitter's Flow: set it on every mapping.
    spec.SetStyle(YAML::EmitterStyle::Flow);
    for (auto kv : spec) kv.second.SetStyle(YAML::EmitterStyle::Flow);
    YAML::Emitter flow;
    flow << YAML::Flow << spec;
    robot = flow.c_str();
  } else {
    robot = f.text(node, "robot");
    if (robot.find_first_not_of(" ") == std::string::npos || robot[robot.find_first_not_of(" ")] != '{') {
      robot = resolve_robot_file(f, node, robot, base_dir);
    }
  }
  try {
    LoadedRobot loaded = load_robot_spec(robot);
    model = std::move(loaded.model);
    notes = std::move(loaded.notes);
    for (const std::string& w : loaded.warnings) notes.push_back("warning: " + w);
  } catch (const std::exception& e) {
    f.fail(node, "robot", e.what());
  }
  return robot;
}

EstimatorSpec parse_estimator(const YamlFields& f, const YAML::Node& node, std::size_t dof) {
  EstimatorSpec e;
  read_yaml(node, f, "estimator", e.settings, dof);
  const YAML::Node links = node.IsMap() ? node["unknown_links"] : YAML::Node();
  for (std::size_t i = 0; i < e.settings.unknown_links.size(); ++i) {
    if (e.settings.unknown_links[i] >= dof) {
      const YAML::Node at = links.IsSequence() ? links[i] : links;
      f.fail(at, "estimator.unknown_links[" + std::to_string(i) + "]",
             "the robot has links 0.." + std::to_string(dof - 1));
    }
  }
  return e;
}

recorder::RecorderSettings parse_recorder(const YamlFields& f, const YAML::Node& node) {
  recorder::RecorderSettings r;
  r.topics = "ntvarm/.*|wire/.*";  // the loop's topics and the wire's side of them
  read_yaml(node, f, "recorder", r);
  return r;
}

VizSpec parse_viz(const YamlFields& f, const YAML::Node& node) {
  VizSpec v;
  if (!node.IsNull()) read_yaml(node, f, "viz", v);
  return v;
}

// The node names a scenario runs (node_set names them after their roles).
std::vector<std::string> node_names(const Scenario& s) {
  std::vector<std::string> names{"plant", "controller"};
  if (s.estimator) names.push_back("estimator");
  if (s.recorder) names.push_back("recorder");
  if (s.wire) names.push_back("wire");
  if (s.viz) names.push_back("viz");
  return names;
}

void parse_supervision(const YamlFields& f, const YAML::Node& root, Scenario& s) {
  const std::vector<std::string> names = node_names(s);
  const auto node_name = [&](const YAML::Node& n, const std::string& key) {
    const std::string name = f.text(n, key);
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const auto& x : names) list += (list.empty() ? "" : ", ") + x;
      f.fail(n, key, "no node '" + name + "' in this scenario (" + list + ")");
    }
    return name;
  };
  if (const YAML::Node sup = root["supervise"]) {
    f.only_keys(sup, "supervise", {"restart", "max_restarts", "tolerate"});
    if (const YAML::Node t = sup["tolerate"]) {
      if (!t.IsSequence()) f.fail(t, "supervise.tolerate", "expected a list of node names");
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::string key = "supervise.tolerate[" + std::to_string(i) + "]";
        const std::string name = node_name(t[i], key);
        if (name == "plant" || name == "controller")
          f.fail(t[i], key, "the run cannot go on without the " + name + " (restart the controller instead)");
        s.supervise.tolerate.push_back(name);
      }
    }
    if (const YAML::Node r = sup["restart"]) {
      if (!r.IsSequence()) f.fail(r, "supervise.restart", "expected a list of node names");
      for (std::size_t i = 0; i < r.size(); ++i) {
        const std::string key = "supervise.restart[" + std::to_string(i) + "]";
        const std::string name = node_name(r[i], key);
        if (name == "plant") f.fail(r[i], key, "the plant holds the simulation: it cannot be restarted");
        s.supervise.restart.push_back(name);
      }
    }
    if (sup["max_restarts"])
      s.supervise.max_restarts = f.count(sup["max_restarts"], "supervise.max_restarts");
  }
  if (const YAML::Node list = root["faults"]) {
    if (!list.IsSequence()) f.fail(list, "faults", "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "faults[" + std::to_string(i) + "]";
      f.only_keys(list[i], where, {"kill", "at", "signal", "down"});
      FaultSpec fault;
      fault.node = node_name(f.required(list[i], where, "kill"), where + ".kill");
      fault.at = f.number(f.required(list[i], where, "at"), where + ".at");
      if (fault.at < 0.0 || fault.at >= s.duration)
        f.fail(list[i]["at"], where + ".at", "must be in [0, duration)");
      if (list[i]["down"]) {
        fault.down = f.number(list[i]["down"], where + ".down");
        const auto& r = s.supervise.restart;
        if (std::find(r.begin(), r.end(), fault.node) == r.end())
          f.fail(list[i]["down"], where + ".down", "only for a node in supervise.restart");
        if (!(fault.down >= 0.0 && fault.at + fault.down < s.duration))
          f.fail(list[i]["down"], where + ".down", "must be >= 0 with at + down < duration");
      }
      if (list[i]["signal"]) {
        fault.signal_name = f.text(list[i]["signal"], where + ".signal");
        if (fault.signal_name == "KILL") {
          fault.signal = SIGKILL;
        } else if (fault.signal_name == "TERM") {
          fault.signal = SIGTERM;
        } else if (fault.signal_name == "INT") {
          fault.signal = SIGINT;
        } else {
          f.fail(list[i]["signal"], where + ".signal", "expected KILL, TERM or INT");
        }
      }
      s.faults.push_back(fault);
    }
    std::stable_sort(s.faults.begin(), s.faults.end(),
                     [](const FaultSpec& a, const FaultSpec& b) { return a.at < b.at; });
  }
}

}  // namespace

std::uint64_t Scenario::steps() const { return static_cast<std::uint64_t>(std::llround(duration / dt)); }

Scenario parse_scenario(const YAML::Node& root, const std::string& source, const std::string& base_dir) {
  return parse_scenario(root, source, base_dir, controller::node_controller_registry(false));
}

Scenario parse_scenario(const YAML::Node& root, const std::string& source, const std::string& base_dir,
                        const ControllerRegistry& registry) {
  const YamlFields f(source);
  Scenario s;
  s.source = source;
  s.document = YAML::Clone(root);
  if (!root.IsDefined() || root.IsNull()) f.fail(root, "robot", "the scenario is empty");
  ScenarioSettings settings;
  read_yaml(root, f, "", settings);
  s.name = settings.name.empty() ? fs::path(source).stem().string() : settings.name;
  for (const char c : s.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      f.fail(root["name"], "name", "use letters, digits, '_', '-' and '.' only (it names the run folder)");
  }
  s.description = settings.description;
  s.robot = resolve_robot(f, root["robot"], base_dir, s.model, s.robot_notes);
  s.dt = settings.dt;
  s.duration = settings.duration;
  if (s.duration / s.dt > 1e9) f.fail(root["duration"], "duration", "more than 10^9 steps");
  s.lockstep = settings.mode == "lockstep";
  if (const YAML::Node sched = root["scheduling"]) {
    if (s.lockstep) f.fail(sched, "scheduling", "only for mode: realtime (a lockstep run is not timed)");
    f.only_keys(sched, "scheduling", {"priority", "placement"});
    SchedulingSpec spec;
    if (sched["priority"]) {
      spec.priority =
          static_cast<int>(std::min<std::uint64_t>(f.count(sched["priority"], "scheduling.priority"), 1000));
      if (!is_loop_priority(spec.priority))
        f.fail(sched["priority"], "scheduling.priority",
               "must be 0 (time-shared) or 2..96 (the loop runs from it - 1 to it + 2)");
    }
    if (sched["placement"]) {
      spec.placement = f.text(sched["placement"], "scheduling.placement");
      if (!is_placement_plan(spec.placement))
        f.fail(sched["placement"], "scheduling.placement", "expected one of " + placement_plan_list());
    }
    s.scheduling = spec;
  }
  s.seed = settings.seed;
  if (settings.domain >= 0) s.domain = static_cast<std::uint32_t>(settings.domain);
  s.loopback = settings.loopback;
  s.background_nice = static_cast<int>(settings.background_nice);
  s.transient = settings.transient;
  if (s.transient >= s.duration) f.fail(root["transient"], "transient", "must be in [0, duration)");
  if (const YAML::Node security = root["security"]) {
    fs::path dir(f.text(security, "security"));
    if (dir.is_relative()) dir = fs::path(base_dir) / dir;
    std::error_code ec;
    if (!fs::exists(dir / "ca.pem", ec) || !fs::exists(dir / "governance.p7s", ec)) {
      f.fail(security, "security",
             "no DDS Security folder " + dir.string() + " (make it with `ntv security init`)");
    }
    s.security_dir = fs::absolute(dir, ec).lexically_normal().string();
  }
  if (const YAML::Node state = root["initial_controller_state"]) {
    fs::path path(f.text(state, "initial_controller_state"));
    if (path.is_relative()) path = fs::path(base_dir) / path;
    std::error_code ec;
    if (!fs::exists(path, ec)) f.fail(state, "initial_controller_state", "no file " + path.string());
    s.initial_controller_state = fs::absolute(path, ec).lexically_normal().string();
  }
  const std::size_t dof = s.model.dof();
  if (root["plant"]) s.plant = plant::read_plant_settings(root["plant"], f, "plant", dof);
  s.controller_yaml = YAML::Clone(f.required(root, "", "controller"));
  s.controller = controller::parse_node_config(root["controller"], source, "controller.", &registry);
  for (const std::string& key : config::FieldNames::of(controller::ControllerRunConfig{})) {
    if (root["controller"].IsMap() && root["controller"][key])
      f.fail(root["controller"][key], "controller." + key,
             "set by the launcher (from the scenario and the run folder)");
  }
  // The controller node would refuse these too, but only once started: build each law here to refuse first.
  const YAML::Node list = root["controller"]["controllers"];
  for (std::size_t i = 0; i < s.controller.host.controllers.size(); ++i) {
    const controller::ControllerSpec& spec = s.controller.host.controllers[i];
    const std::string where = "controller.controllers[" + std::to_string(i) + "]";
    try {
      (void)registry.make(spec.type, s.model, spec.params);
    } catch (const config::ParamError& e) {
      const YAML::Node given = list[i]["params"] ? list[i]["params"][e.key()] : YAML::Node();
      f.fail(given ? given : list[i], where + ".params." + e.key(), e.what_alone());
    } catch (const std::exception& e) {
      f.fail(list[i], where, e.what());
    }
  }
  const auto known = [&](const std::string& name) {
    for (const auto& spec : s.controller.host.controllers) {
      if (spec.name == name) return true;
    }
    return false;
  };
  if (!known(s.controller.host.active))
    f.fail(root["controller"], "controller.active", "no controller of that name");
  for (const std::string& name : s.controller.host.shadow) {
    if (!known(name)) f.fail(root["controller"], "controller.shadow", "no controller named " + name);
  }
  try {
    (void)controller::make_trajectory(s.controller.trajectory, dof);
  } catch (const std::invalid_argument& e) {
    f.fail(root["controller"], "controller.trajectory", e.what());
  }
  if (root["estimator"]) s.estimator = parse_estimator(f, root["estimator"], dof);
  if (root["recorder"]) s.recorder = parse_recorder(f, root["recorder"]);
  if (root["viz"]) s.viz = parse_viz(f, root["viz"]);
  if (root["wire"]) {
    if (!root["wire"].IsMap()) f.fail(root["wire"], "wire", "expected a mapping (wire_node's configuration)");
    s.wire = WireSpec{YAML::Clone(root["wire"])};
    // wire_node would refuse a bad section too, but only once started: check it here with its own parser.
    try {
      wire::WireConfig config = wire::parse_wire_config(root["wire"], YamlFields(source, "wire."),
                                                        [&](wire::WireConfig& w) { w.dt = s.dt; });
      config.resolve();
    } catch (const YamlError&) {
      throw;
    } catch (const std::exception& e) {
      f.fail(root["wire"], "wire", e.what());
    }
  }
  parse_supervision(f, root, s);
  check_scenario(s, root, f);
  return s;
}

Scenario load_scenario(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  return parse_scenario(root, path, fs::path(path).parent_path().string());
}

}  // namespace ntvarm::launch
