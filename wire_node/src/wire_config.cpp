#include "ntvarm/wire/wire_config.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "ntvarm/node/config_archives.hpp"

namespace ntvarm::wire {

namespace {

// Bounds of the WireStatus / WireControl / NodeStatus string fields.
constexpr std::size_t kNameBound = 31, kTopicBound = 64, kFullTopicBound = 96;

std::string list_relays(const WireConfig& c) {
  std::string s;
  for (const RelaySpec& r : c.relays) s += (s.empty() ? "" : ", ") + r.topic + "@" + to_string(r.direction);
  return s.empty() ? "none" : s;
}

}  // namespace

Direction parse_direction(std::string_view text) {
  if (text == "state") return Direction::state;
  if (text == "command") return Direction::command;
  throw std::invalid_argument(
      "unknown direction '" + std::string(text) +
      "' (state: plant side -> behind the wire; command: behind the wire -> plant side)");
}

Mode parse_mode(std::string_view text) {
  if (text == "lockstep") return Mode::lockstep;
  if (text == "realtime") return Mode::realtime;
  throw std::invalid_argument("unknown mode '" + std::string(text) + "' (lockstep, realtime)");
}

RelayQos parse_relay_qos(std::string_view text) {
  if (text == "keep_all") return RelayQos::keep_all;
  if (text == "reliable") return RelayQos::reliable;
  if (text == "best_effort") return RelayQos::best_effort;
  if (text == "latched") return RelayQos::latched;
  throw std::invalid_argument("unknown qos '" + std::string(text) +
                              "' (keep_all, reliable, best_effort, latched)");
}

std::string to_string(Direction d) { return d == Direction::state ? "state" : "command"; }
std::string to_string(Mode m) { return m == Mode::lockstep ? "lockstep" : "realtime"; }
std::string to_string(RelayQos q) {
  switch (q) {
    case RelayQos::keep_all:
      return "keep_all";
    case RelayQos::reliable:
      return "reliable";
    case RelayQos::best_effort:
      return "best_effort";
    case RelayQos::latched:
      return "latched";
  }
  return "keep_all";
}

const WireMessageType& RelaySpec::message_type() const {
  const WireMessageType* t = find_message_type(type);
  if (!t) throw std::logic_error("relay " + topic + ": type not resolved");
  return *t;
}

std::string WireConfig::input_topic(const RelaySpec& r) const {
  return r.direction == Direction::state ? r.topic : prefix + r.topic;
}

std::string WireConfig::output_topic(const RelaySpec& r) const {
  return r.direction == Direction::state ? prefix + r.topic : r.topic;
}

RelaySpec* WireConfig::find(std::string_view topic, Direction direction) {
  for (RelaySpec& r : relays) {
    if (r.topic == topic && r.direction == direction) return &r;
  }
  return nullptr;
}

const RelaySpec* WireConfig::find(std::string_view topic, Direction direction) const {
  return const_cast<WireConfig*>(this)->find(topic, direction);
}

std::vector<RelaySpec> default_relays() {
  RelaySpec state, command;
  state.topic = std::string(msg::MessageTraits<msg::JointState>::default_topic);
  state.direction = Direction::state;
  command.topic = std::string(msg::MessageTraits<msg::JointCommand>::default_topic);
  command.direction = Direction::command;
  return {state, command};
}

void check_applicable(const ImpairmentSettings& s, PayloadKind kind, std::string_view topic) {
  if (kind == PayloadKind::pass_through && s.any()) {
    throw std::invalid_argument(
        "relay " + std::string(topic) +
        ": only JointState and JointCommand relays take impairments (others are passed "
        "on unimpaired)");
  }
  if (kind == PayloadKind::joint_command && s.noise.active()) {
    throw std::invalid_argument("relay " + std::string(topic) +
                                ": noise_q/noise_qd apply to JointState only");
  }
}

void WireConfig::resolve() {
  if (name.empty() || name.size() > kNameBound) {
    throw std::invalid_argument("name '" + name + "' must have 1 to 31 characters");
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("dt must be > 0");
  if (!(status_period > 0.0) || !std::isfinite(status_period)) {
    throw std::invalid_argument("status_period must be > 0");
  }
  if (expect_far < 0) throw std::invalid_argument("expect_far must be >= 0");
  if (!(start_timeout >= 0.0) || !(duration >= 0.0)) {
    throw std::invalid_argument("start_timeout and duration must be >= 0");
  }
  if (realtime_priority < 0 || realtime_priority > 99)
    throw std::invalid_argument("realtime_priority must be 0..99");
  if (prefix.empty())
    throw std::invalid_argument("prefix must not be empty (both sides would share the topics)");
  if (relays.empty()) relays = default_relays();
  std::set<std::pair<std::string, Direction>> seen;
  for (RelaySpec& r : relays) {
    if (r.topic.empty()) throw std::invalid_argument("a relay has an empty topic");
    const std::string where = "relay " + r.topic + "@" + to_string(r.direction);
    if (!seen.insert({r.topic, r.direction}).second) throw std::invalid_argument(where + ": given twice");
    if (r.topic.size() > kTopicBound || (prefix + r.topic).size() > kFullTopicBound) {
      throw std::invalid_argument(where + ": topic too long (64 characters, 96 with the prefix)");
    }
    const WireMessageType* t = r.type.empty() ? message_type_for_topic(r.topic) : find_message_type(r.type);
    if (!t) {
      std::string known;
      for (const WireMessageType& m : wire_message_types())
        known += (known.empty() ? "" : ", ") + std::string(m.name);
      throw std::invalid_argument(where +
                                  (r.type.empty() ? ": cannot tell the message type from the topic; give type"
                                                  : ": unknown type '" + r.type + "'") +
                                  " (" + known + ")");
    }
    r.type = std::string(t->name);
    if (!r.required) r.required = t->kind != PayloadKind::pass_through;
    r.impairments.validate();
    check_applicable(r.impairments, t->kind, r.topic);
  }
}

WireConfig parse_wire_config(const YAML::Node& node, const YamlFields& f,
                             const std::function<void(WireConfig&)>& before_relays) {
  WireConfig c;
  if (node && !node.IsNull()) read_yaml(node, f, "", c);
  if (before_relays) before_relays(c);
  if (!node || node.IsNull()) return c;
  const auto wrap = [&](const YAML::Node& n, const std::string& key, auto&& body) {
    try {
      body();
    } catch (const YamlError&) {
      throw;
    } catch (const std::exception& e) {
      f.fail(n, key, e.what());
    }
  };
  c.relays = read_yaml_list<RelaySpec>(node["relays"], f, "relays");
  for (std::size_t i = 0; i < c.relays.size(); ++i) {
    const YAML::Node r = node["relays"][i];
    const std::string where = "relays[" + std::to_string(i) + "]";
    RelaySpec& spec = c.relays[i];
    if (r["required"]) spec.required = f.boolean(r["required"], where + ".required");
    if (const YAML::Node imp = r["impair"]) {
      const std::string key = where + ".impair";
      if (imp.IsScalar()) {
        wrap(imp, key, [&] { apply_settings(spec.impairments, imp.Scalar(), c.dt); });
      } else if (imp.IsMap()) {
        for (const auto& kv : imp) {
          const std::string k = kv.first.as<std::string>();
          if (!kv.second.IsScalar()) f.fail(kv.second, key + "." + k, "expected a value");
          wrap(kv.first, key + "." + k,
               [&] { apply_setting(spec.impairments, k, kv.second.Scalar(), c.dt); });
        }
        wrap(imp, key, [&] { spec.impairments.validate(); });
      } else {
        f.fail(imp, key, "expected a mapping of impairments or a string \"key=value,...\"");
      }
    }
  }
  return c;
}

WireConfig load_wire_config(const std::string& path, const std::function<void(WireConfig&)>& before_relays) {
  const YAML::Node root = load_yaml_file(path);
  return parse_wire_config(root, YamlFields(path), before_relays);
}

void add_relay_option(WireConfig& c, std::string_view text) {
  const std::size_t at = text.find('@');
  if (at == std::string_view::npos || at == 0) {
    throw std::invalid_argument("--relay '" + std::string(text) + "': expected TOPIC@DIRECTION[:TYPE]");
  }
  const std::size_t colon = text.find(':', at);
  if (c.relays.empty()) c.relays = default_relays();
  RelaySpec r;
  r.topic = std::string(text.substr(0, at));
  r.direction = parse_direction(
      text.substr(at + 1, colon == std::string_view::npos ? std::string_view::npos : colon - at - 1));
  if (colon != std::string_view::npos) r.type = std::string(text.substr(colon + 1));
  if (RelaySpec* existing = c.find(r.topic, r.direction)) {
    if (!r.type.empty()) existing->type = r.type;
    return;
  }
  c.relays.push_back(std::move(r));
}

void apply_impair_option(WireConfig& c, std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    throw std::invalid_argument("--impair '" + std::string(text) + "': expected TOPIC[@DIRECTION]:SETTINGS");
  }
  const std::string_view target = text.substr(0, colon), settings = text.substr(colon + 1);
  const std::size_t at = target.find('@');
  const std::string topic(target.substr(0, at));
  if (c.relays.empty()) c.relays = default_relays();
  RelaySpec* relay = nullptr;
  if (at != std::string_view::npos) {
    relay = c.find(topic, parse_direction(target.substr(at + 1)));
  } else {
    for (RelaySpec& r : c.relays) {
      if (r.topic != topic) continue;
      if (relay) {
        throw std::invalid_argument("--impair '" + std::string(text) + "': " + topic +
                                    " is relayed in both directions; write TOPIC@state or TOPIC@command");
      }
      relay = &r;
    }
  }
  if (!relay) {
    throw std::invalid_argument("--impair '" + std::string(text) + "': no relay for " + std::string(target) +
                                " (relays: " + list_relays(c) + ")");
  }
  try {
    apply_settings(relay->impairments, settings, c.dt);
  } catch (const std::exception& e) {
    throw std::invalid_argument("--impair '" + std::string(text) + "': " + e.what());
  }
}

}  // namespace ntvarm::wire
