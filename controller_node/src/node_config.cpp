#include "ntvarm/controller/node_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/node/config_archives.hpp"
#include "ntvarm/node/yaml_fields.hpp"

namespace ntvarm::controller {

namespace {

// Numbers stay numbers (.inf included: a declaration says where it is allowed), anything else is a name.
ControllerParams params(const YamlFields& c, const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) c.fail(node, where, "expected a mapping of key: number, list of numbers or name");
  ControllerParams out;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>(), at = where + "." + key;
    const YAML::Node& value = kv.second;
    const auto number = [&](const YAML::Node& n, const std::string& k) {
      if (!n.IsScalar()) c.fail(n, k, "expected a number");
      double v = 0.0;
      if (!YAML::convert<double>::decode(n, v)) c.fail(n, k, "'" + n.Scalar() + "' is not a number");
      if (std::isnan(v)) c.fail(n, k, "must be a number");
      return v;
    };
    double v = 0.0;
    if (value.IsScalar() && YAML::convert<double>::decode(value, v)) {
      out[key] = {number(value, at)};
    } else if (value.IsScalar()) {
      out[key] = value.Scalar();
    } else if (value.IsSequence()) {
      std::vector<double> numbers;
      for (std::size_t i = 0; i < value.size(); ++i)
        numbers.push_back(number(value[i], at + "[" + std::to_string(i) + "]"));
      if (numbers.empty()) c.fail(value, at, "empty list");
      out[key] = numbers;
    } else {
      c.fail(value, at, "expected a number, a list of numbers or a name");
    }
  }
  return out;
}

// Checks a controller's parameters against its type's declaration, so that a bad key is refused at its own
// line before the node starts (sizes that depend on the robot are checked when the controller is built).
void check_params(const YamlFields& c, const ControllerRegistry& registry, const YAML::Node& item,
                  const std::string& where, const ControllerSpec& spec) {
  if (!registry.find(spec.type)) {
    std::string list;
    for (const auto& t : registry.types()) list += (list.empty() ? "" : ", ") + t;
    c.fail(item["type"], where + ".type",
           "unknown controller type '" + spec.type + "' (known: " + list + ")");
  }
  try {
    (void)registry.read_params(spec.type, spec.params, 0);
  } catch (const config::ParamError& e) {
    const YAML::Node params = item["params"];
    const YAML::Node at = params && params[e.key()] ? params[e.key()] : item;
    c.fail(at, where + ".params." + e.key(), e.what_alone());
  }
}

JointProfile profile(const YamlFields& c, const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) c.fail(node, where, "expected a mapping with a type");
  if (!node["type"]) c.fail(node, where + ".type", "missing");
  const std::string type = c.text(node["type"], where + ".type");
  std::map<std::string, double> values;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key != "type") values[key] = c.number(kv.second, where + "." + key);
  }
  try {
    return make_profile(type, values);
  } catch (const std::invalid_argument& e) {
    c.fail(node, where, e.what());
  }
}

NodeConfig parse(const YAML::Node& root, const YamlFields& c, const ControllerRegistry& registry) {
  NodeConfig config;
  if (!root.IsDefined() || root.IsNull()) c.fail(root, "controllers", "the file is empty");
  read_yaml(root, c, "", config);
  const YAML::Node list = root["controllers"];
  if (!list.IsSequence() || list.size() == 0) c.fail(list, "controllers", "expected a non-empty list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string where = "controllers[" + std::to_string(i) + "]";
    c.only_keys(item, where, {"name", "type", "params"});
    ControllerSpec spec;
    if (!item["type"]) c.fail(item, where + ".type", "missing");
    spec.type = c.text(item["type"], where + ".type");
    spec.name = item["name"] ? c.text(item["name"], where + ".name") : spec.type;
    if (item["params"]) spec.params = params(c, item["params"], where + ".params");
    check_params(c, registry, item, where, spec);
    config.host.controllers.push_back(std::move(spec));
  }
  if (config.host.active.empty()) config.host.active = config.host.controllers.front().name;
  if (root["hold"]) config.host.hold_params = params(c, root["hold"], "hold");
  if (const YAML::Node sw = root["switches"]) {
    if (!sw.IsSequence()) c.fail(sw, "switches", "expected a list");
    for (std::size_t i = 0; i < sw.size(); ++i) {
      const std::string where = "switches[" + std::to_string(i) + "]";
      c.only_keys(sw[i], where, {"controller", "at_step", "blend_steps", "to", "at", "blend"});
      ScheduledSwitch s;
      const auto either = [&](const char* a, const char* b) -> YAML::Node {
        if (sw[i][a] && sw[i][b]) c.fail(sw[i], where, std::string("give ") + a + " or " + b + ", not both");
        return sw[i][a] ? sw[i][a] : sw[i][b];
      };
      const YAML::Node to = either("controller", "to");
      if (!to) c.fail(sw[i], where + ".to", "missing");
      s.controller = c.text(to, where + ".to");
      if (sw[i]["at_step"] && sw[i]["at"]) c.fail(sw[i], where, "give at_step or at, not both");
      if (sw[i]["at"]) {
        const double at = c.number(sw[i]["at"], where + ".at");
        if (!(at >= 0.0) || !std::isfinite(at)) c.fail(sw[i]["at"], where + ".at", "must be a time >= 0");
        s.at_time = at;
      } else if (sw[i]["at_step"]) {
        s.at_step = c.count(sw[i]["at_step"], where + ".at_step");
      } else {
        c.fail(sw[i], where + ".at", "missing (at: seconds, or at_step)");
      }
      if (const YAML::Node blend = either("blend_steps", "blend")) {
        const std::uint64_t b = c.count(blend, where + ".blend");
        if (b > 1000000) c.fail(blend, where + ".blend", "more than 10^6 steps");
        s.blend_steps = static_cast<std::uint32_t>(b);
      }
      const auto key = [](const ScheduledSwitch& x) { return x.at_time ? *x.at_time : -1.0; };
      if (!config.switches.empty() && config.switches.back().at_time.has_value() != s.at_time.has_value())
        c.fail(sw[i], where, "switches must all use at or all use at_step");
      if (!config.switches.empty() && s.at_time && key(s) <= key(config.switches.back()))
        c.fail(sw[i], where + ".at", "switches must be in increasing time order");
      if (!config.switches.empty() && !s.at_time && s.at_step <= config.switches.back().at_step) {
        c.fail(sw[i], where + ".at_step", "switches must be in increasing at_step order");
      }
      config.switches.push_back(s);
    }
  }
  if (const YAML::Node t = root["trajectory"]) {
    if (!t.IsMap()) c.fail(t, "trajectory", "expected a mapping (a profile, or joints: [profiles])");
    if (t["joints"]) {
      c.only_keys(t, "trajectory", {"joints"});
      const YAML::Node joints = t["joints"];
      if (!joints.IsSequence() || joints.size() == 0)
        c.fail(joints, "trajectory.joints", "expected a non-empty list");
      config.trajectory.clear();
      for (std::size_t i = 0; i < joints.size(); ++i) {
        config.trajectory.push_back(profile(c, joints[i], "trajectory.joints[" + std::to_string(i) + "]"));
      }
    } else {
      config.trajectory = {profile(c, t, "trajectory")};
    }
  }
  return config;
}

double take(std::map<std::string, double>& values, const std::string& key, double fallback) {
  const auto it = values.find(key);
  if (it == values.end()) return fallback;
  const double v = it->second;
  values.erase(it);
  return v;
}

}  // namespace

JointProfile make_profile(const std::string& type, const std::map<std::string, double>& given) {
  std::map<std::string, double> v = given;
  auto done = [&](JointProfile p) {
    if (!v.empty()) {
      throw std::invalid_argument("profile " + type + ": unknown parameter '" + v.begin()->first + "'");
    }
    return p;
  };
  if (type == "cosine") {
    const double f = take(v, "frequency", 1.0), a = take(v, "amplitude", 1.0), o = take(v, "offset", 0.0);
    return done(CosineProfile(f, a, o));
  }
  if (type == "sine") {
    const double f = take(v, "frequency", 1.0), a = take(v, "amplitude", 1.0), o = take(v, "offset", 1.0);
    return done(SineProfile(f, a, o));
  }
  if (type == "step") {
    const double from = take(v, "from", 0.0), to = take(v, "to", 1.0), time = take(v, "time", 0.0),
                 smoothing = take(v, "smoothing", 0.0);
    return done(StepProfile(from, to, time, smoothing));
  }
  if (type == "minimum_jerk") {
    const double from = take(v, "from", 0.0), to = take(v, "to", 1.0), start = take(v, "start", 0.0),
                 duration = take(v, "duration", 1.0);
    return done(MinimumJerkProfile(from, to, start, duration));
  }
  if (type == "hold") return done(HoldProfile(take(v, "value", 0.0)));
  throw std::invalid_argument("unknown trajectory type '" + type +
                              "' (cosine, sine, step, minimum_jerk, hold)");
}

JointwiseTrajectory make_trajectory(const std::vector<JointProfile>& profiles, std::size_t dof) {
  if (profiles.size() == 1) return JointwiseTrajectory(profiles.front(), dof);
  if (profiles.size() != dof) {
    throw std::invalid_argument("trajectory has " + std::to_string(profiles.size()) +
                                " joint profiles, the robot " + std::to_string(dof) + " joints");
  }
  return JointwiseTrajectory(profiles);
}

NodeConfig parse_node_config(const YAML::Node& root, const std::string& source, const std::string& key_prefix,
                             const ControllerRegistry* registry) {
  const YamlFields c(source, key_prefix);
  try {
    return parse(root, c, registry ? *registry : node_controller_registry(true));
  } catch (const YamlError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": " + key_prefix + e.msg);
  }
}

NodeConfig parse_node_config(const std::string& yaml_text, const std::string& source) {
  return parse_node_config(parse_yaml(yaml_text, source), source, "");
}

NodeConfig load_node_config(const std::string& path) {
  return parse_node_config(load_yaml_file(path), path, "");
}

}  // namespace ntvarm::controller
