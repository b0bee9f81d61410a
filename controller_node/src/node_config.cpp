#include "ntvarm/controller/node_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "ntvarm/node/yaml_fields.hpp"

namespace ntvarm::controller {

namespace {

ControllerParams params(const YamlFields& c, const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) c.fail(node, where, "expected a mapping of key: number or list");
  ControllerParams out;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    out[key] = c.numbers(kv.second, where + "." + key);
  }
  return out;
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

NodeConfig parse(const YAML::Node& root, const YamlFields& c) {
  NodeConfig config;
  if (!root.IsDefined() || root.IsNull()) c.fail(root, "controllers", "the file is empty");
  c.only_keys(root, "",
              {"controllers", "active", "shadow", "blend_steps", "hold", "trajectory",
               "estimate_latency_steps", "estimate_every", "switches", "takeover_blend_steps",
               "takeover_hold_mode", "takeover_hold_damping", "save_state_every"});
  const YAML::Node list = root["controllers"];
  if (!list) c.fail(root, "controllers", "missing");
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
    config.host.controllers.push_back(std::move(spec));
  }
  config.host.active =
      root["active"] ? c.text(root["active"], "active") : config.host.controllers.front().name;
  if (const YAML::Node shadow = root["shadow"]) {
    if (shadow.IsScalar()) {
      config.host.shadow.push_back(c.text(shadow, "shadow"));
    } else if (shadow.IsSequence()) {
      for (std::size_t i = 0; i < shadow.size(); ++i) {
        config.host.shadow.push_back(c.text(shadow[i], "shadow[" + std::to_string(i) + "]"));
      }
    } else {
      c.fail(shadow, "shadow", "expected a name or a list of names");
    }
  }
  if (root["blend_steps"]) {
    const std::uint64_t b = c.count(root["blend_steps"], "blend_steps");
    if (b > 1000000) c.fail(root["blend_steps"], "blend_steps", "more than 10^6 steps");
    config.host.blend_steps = static_cast<std::uint32_t>(b);
  }
  if (root["takeover_blend_steps"]) {
    const std::uint64_t b = c.count(root["takeover_blend_steps"], "takeover_blend_steps");
    if (b > 1000000) c.fail(root["takeover_blend_steps"], "takeover_blend_steps", "more than 10^6 steps");
    config.takeover.blend_steps = static_cast<std::uint32_t>(b);
  }
  if (root["takeover_hold_mode"]) {
    config.takeover.hold_mode = c.text(root["takeover_hold_mode"], "takeover_hold_mode");
    if (config.takeover.hold_mode != "gravity" && config.takeover.hold_mode != "zero")
      c.fail(root["takeover_hold_mode"], "takeover_hold_mode", "expected gravity or zero (the plant's hold)");
  }
  if (root["takeover_hold_damping"]) {
    config.takeover.hold_damping = c.number(root["takeover_hold_damping"], "takeover_hold_damping");
    if (!(config.takeover.hold_damping >= 0.0) || !std::isfinite(config.takeover.hold_damping))
      c.fail(root["takeover_hold_damping"], "takeover_hold_damping", "must be a non-negative number");
  }
  if (root["save_state_every"])
    config.save_state_every = c.count(root["save_state_every"], "save_state_every");
  if (root["hold"]) config.host.hold_params = params(c, root["hold"], "hold");
  if (root["estimate_latency_steps"]) {
    config.host.estimate_latency_steps = c.count(root["estimate_latency_steps"], "estimate_latency_steps");
  }
  if (root["estimate_every"]) config.estimate_every = c.count(root["estimate_every"], "estimate_every");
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

NodeConfig parse_node_config(const YAML::Node& root, const std::string& source,
                             const std::string& key_prefix) {
  const YamlFields c(source, key_prefix);
  try {
    return parse(root, c);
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
