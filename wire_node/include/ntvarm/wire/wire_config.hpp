// The configuration of a wire node: which topics it relays in which direction, with which impairments, in
// which mode. Declared once (WireConfig::Serialize, RelaySpec::Serialize; `ntv describe node wire` lists
// the keys), read from YAML (a file of its own, or the `wire:` section of a scenario) and from the flags
// generated from the same declaration (which override the file). For example:
//
//   mode: lockstep
//   dt: 0.001
//   seed: 1
//   relays:                    # default: the two below, unimpaired
//     - topic: ntvarm/joint_state     # the plant-side name
//       direction: state              # state: reads TOPIC, writes PREFIX+TOPIC; command: the reverse
//       impair: {delay: 5steps, loss: 5%, noise_q: 0.001}   # or a string "delay=5steps,loss=5%"
//     - topic: ntvarm/joint_command
//       direction: command
//       impair: {loss: 0.05}
//     - {topic: ntvarm/reference, direction: command, type: Reference, qos: keep_all, required: false}
// Only JointState and JointCommand relays take impairments (impairment_settings.hpp), noise only JointState.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/wire/impairment_settings.hpp"
#include "ntvarm/wire/message_types.hpp"

namespace ntvarm::wire {

enum class Direction { state, command };
enum class Mode { lockstep, realtime };
enum class RelayQos { keep_all, reliable, best_effort, latched };

inline auto enum_names(Direction) {
  return std::array{std::pair{Direction::state, "state"}, std::pair{Direction::command, "command"}};
}
inline auto enum_names(Mode) {
  return std::array{std::pair{Mode::lockstep, "lockstep"}, std::pair{Mode::realtime, "realtime"}};
}
inline auto enum_names(RelayQos) {
  using Q = RelayQos;
  return std::array{std::pair{Q::keep_all, "keep_all"}, std::pair{Q::reliable, "reliable"},
                    std::pair{Q::best_effort, "best_effort"}, std::pair{Q::latched, "latched"}};
}

/// "state"/"command", "lockstep"/"realtime", "keep_all"/...; throw std::invalid_argument naming the value.
Direction parse_direction(std::string_view text);
Mode parse_mode(std::string_view text);
RelayQos parse_relay_qos(std::string_view text);
std::string to_string(Direction direction);
std::string to_string(Mode mode);
std::string to_string(RelayQos qos);

struct RelaySpec {
  std::string topic;  // plant-side name
  Direction direction = Direction::state;
  std::string type;  // short type name; empty: resolved from the topic by resolve()
  RelayQos qos = RelayQos::keep_all;
  std::optional<bool> required;  // empty: resolved (true for the loop's types)
  ImpairmentSettings impairments;

  const WireMessageType& message_type() const;  // after resolve(); throws std::logic_error before
  bool is_required() const { return required.value_or(false); }

  // `required` and `impair` are read by parse_wire_config (an optional flag; a mapping or a string).
  template <class Archive>
  void Serialize(Archive* a) {
    config::External required_text{"bool", "true for JointState and JointCommand relays"};
    config::External impair{"mapping or \"key=value,...\"", "none"};
    a->Visit(NTVARM_FIELD(topic).doc("the plant-side topic name").required());
    a->Visit(NTVARM_FIELD(direction)
                 .doc("state: reads TOPIC, writes PREFIX+TOPIC; command: the reverse")
                 .required());
    a->Visit(NTVARM_FIELD(type).doc("short type name; empty: the type whose default topic it is"));
    a->Visit(NTVARM_FIELD(qos).doc("the relay's reader and writer QoS"));
    a->Visit(
        config::field("required", &required_text).doc("wait for the far side before opening the plant side"));
    a->Visit(config::field("impair", &impair).doc("impairments (impairment_settings.hpp)"));
  }
};

struct WireConfig {
  std::string name = "wire";
  Mode mode = Mode::lockstep;
  double dt = 1e-3;
  std::uint64_t seed = 1;
  std::string prefix = "wire/";
  double status_period = 1.0;
  std::uint64_t status_every = 1000;
  int expect_far = 1;
  double start_timeout = 30.0;
  // By identity (node names), each checked on the wire's side: the nodes behind the wire whose readers
  // the state relays' outputs and whose writers the command relays' inputs must have matched before the
  // plant side opens (none named: expect_far endpoints of any node), and the plant whose READY the wire
  // waits for, and whose endpoints the plant side must have matched, before it relays.
  std::vector<std::string> far_readers, far_writers;
  std::string plant;
  // Named observers, "NAME" or "NAME@TOPIC_REGEX" (node::Observer): each writer (status, node status, every
  // relay's output) must have matched a reader of every observer that reads its topic before the node
  // writes its first status and READY (an output opened later: before the first relayed sample), up to
  // start_timeout; then the node fails naming who is missing on which topic.
  std::vector<std::string> observers;
  double duration = 0.0;
  int realtime_priority = 0;
  std::vector<RelaySpec> relays;  // empty after parsing: default_relays() are used by resolve()
  std::string summary;            // write the summary JSON here too

  template <class Archive>
  void Serialize(Archive* a) {
    config::External relay_list{"list of {" + config::field_names_of(RelaySpec{}) + "}",
                                "ntvarm/joint_state@state, ntvarm/joint_command@command"};
    a->Visit(NTVARM_FIELD(name).doc("node name (NodeStatus, WireStatus.node), 1..31 characters"));
    a->Visit(
        NTVARM_FIELD(mode).doc("lockstep (delays in steps of dt, deterministic) or realtime (wall clock)"));
    a->Visit(NTVARM_FIELD(dt)
                 .doc("the plant's step: lockstep delays count in steps of dt; \"5steps\" = 5 dt")
                 .unit("s")
                 .positive());
    a->Visit(NTVARM_FIELD(seed).doc("every random draw derives from it"));
    a->Visit(NTVARM_FIELD(prefix).doc("topics behind the wire: prefix + topic"));
    a->Visit(
        NTVARM_FIELD(status_period).doc("realtime: time between WireStatus samples").unit("s").positive());
    a->Visit(NTVARM_FIELD(status_every).doc("lockstep: input steps between WireStatus samples (0: never)"));
    a->Visit(NTVARM_FIELD(expect_far)
                 .doc("without far_readers/far_writers: readers/writers behind the wire (of any node, a "
                      "recorder's too) each required relay waits for")
                 .min(0));
    a->Visit(NTVARM_FIELD(start_timeout)
                 .doc("time to wait for them (then it starts anyway, with a warning)")
                 .unit("s")
                 .non_negative());
    a->Visit(NTVARM_FIELD(far_readers)
                 .doc("nodes behind the wire whose readers the state relays must have matched (by name)"));
    a->Visit(NTVARM_FIELD(far_writers)
                 .doc("nodes behind the wire whose writers the command relays must have matched (by name)"));
    a->Visit(
        NTVARM_FIELD(plant).doc("the plant (by name): wait for its READY before relaying (empty: the "
                                "node that writes the plant-side states)"));
    a->Visit(NTVARM_FIELD(observers).doc(
        "nodes (NAME or NAME@TOPIC_REGEX) that must get whole what the wire writes: it waits "
        "for their readers on each writer, then fails naming who is missing (launcher: the "
        "recorder)"));
    a->Visit(NTVARM_FIELD(duration)
                 .doc("wall time to run; 0: until the plant reports FINISHED (or SIGINT/SIGTERM)")
                 .unit("s")
                 .non_negative());
    a->Visit(NTVARM_FIELD(realtime_priority)
                 .doc("realtime: SCHED_FIFO priority for the node (0: normal scheduling)")
                 .min(0)
                 .max(99));
    a->Visit(config::field("relays", &relay_list).doc("the relayed topics"));
    a->Visit(NTVARM_FIELD(summary).doc("summary JSON (counts per relay; empty: printed only)"));
  }

  std::string input_topic(const RelaySpec& relay) const;
  std::string output_topic(const RelaySpec& relay) const;
  /// The relay of that topic and direction; nullptr if none.
  RelaySpec* find(std::string_view topic, Direction direction);
  const RelaySpec* find(std::string_view topic, Direction direction) const;

  /// Fills in the defaults (relays, types, required) and checks everything: names fit the messages' bounds,
  /// relays are unique, types known, impairments only where they apply, numbers in range. Throws
  /// std::invalid_argument naming what is wrong.
  void resolve();
};

/// The default relays: ntvarm/joint_state (state) and ntvarm/joint_command (command), unimpaired.
std::vector<RelaySpec> default_relays();

/// Checks that `settings` can be applied to a relay carrying `kind`; throws std::invalid_argument saying why
/// not (impairments on a pass-through relay, noise on commands).
void check_applicable(const ImpairmentSettings& settings, PayloadKind kind, std::string_view topic);

/// Reads a mapping of the declared keys. `before_relays` (the command line's options) is applied to the
/// top-level fields before the relays are read, so a dt given there is the one "steps" units convert with.
/// Throws YamlError "source:line: key: what". Does not resolve().
WireConfig parse_wire_config(const YAML::Node& node, const YamlFields& fields,
                             const std::function<void(WireConfig&)>& before_relays = {});
WireConfig load_wire_config(const std::string& path,
                            const std::function<void(WireConfig&)>& before_relays = {});

/// --relay TOPIC@DIRECTION[:TYPE]: adds a relay (to the default ones when the configuration has none yet);
/// an existing topic and direction is kept (its type replaced when TYPE is given).
void add_relay_option(WireConfig& config, std::string_view text);
/// --impair TOPIC[@DIRECTION]:SETTINGS: applies SETTINGS to that relay (adding it when it is one of the
/// default relays and the configuration has no relays yet). The direction may be left out when the topic is
/// relayed in one direction only.
void apply_impair_option(WireConfig& config, std::string_view text);

}  // namespace ntvarm::wire
