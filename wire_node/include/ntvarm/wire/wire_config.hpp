// The configuration of a wire node: which topics it relays in which direction, with which impairments, in
// which mode. Read from YAML (a file of its own, or the `wire:` section of a scenario) and from the command
// line (which overrides the file).
//
//   name: wire                 # node name (NodeStatus, WireStatus.node), 1..31 characters
//   mode: lockstep             # lockstep (delays in steps of dt, deterministic) or realtime (wall clock)
//   dt: 0.001                  # the plant's step [s]: lockstep delays count in steps of dt; "5steps" = 5 dt
//   seed: 1                    # every random draw derives from it
//   prefix: wire/              # topics behind the wire: prefix + topic
//   status_period: 1.0         # realtime: s between periodic WireStatus samples
//   status_every: 1000         # lockstep: input steps between periodic WireStatus samples (0: never)
//   expect_far: 1              # readers/writers behind the wire each required relay waits for (a recorder's
//                              # reader counts too; the command relay's writer is the controller's own)
//   start_timeout: 30          # s to wait for them (then it starts anyway, with a warning)
//   start_settle: 0.3          # s between seeing them and opening the plant side
//   duration: 0                # wall s to run; 0: until the plant reports FINISHED (or SIGINT/SIGTERM)
//   realtime_priority: 0       # realtime: SCHED_FIFO priority 1..99 for the node (0: normal scheduling)
//   relays:                    # default: the two below, unimpaired
//     - topic: ntvarm/joint_state     # the plant-side name
//       direction: state              # state: reads TOPIC, writes PREFIX+TOPIC; command: the reverse
//       impair: {delay: 5steps, loss: 5%, noise_q: 0.001}   # or a string "delay=5steps,loss=5%"
//     - topic: ntvarm/joint_command
//       direction: command
//       impair: {loss: 0.05}
//     - {topic: ntvarm/reference, direction: command, type: Reference, qos: keep_all, required: false}
// Relay keys: topic (required), direction (required), type (default: the type whose default topic it is),
// qos (keep_all [default], reliable, best_effort, latched), required (default: true for JointState and
// JointCommand relays; wait for the far side before opening the plant side), impair (see
// impairment_settings.hpp; only JointState and JointCommand relays take impairments, noise only JointState).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/wire/impairment_settings.hpp"
#include "ntvarm/wire/message_types.hpp"

namespace ntvarm::wire {

enum class Direction { state, command };
enum class Mode { lockstep, realtime };
enum class RelayQos { keep_all, reliable, best_effort, latched };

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
  double start_settle = 0.3;
  double duration = 0.0;
  int realtime_priority = 0;
  std::vector<RelaySpec> relays;  // empty after parsing: default_relays() are used by resolve()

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

/// Reads a mapping with the keys above. `dt_override` (the command line's --dt) replaces the file's dt before
/// any "steps" unit is converted. Throws YamlError "source:line: key: what". Does not resolve().
WireConfig parse_wire_config(const YAML::Node& node, const YamlFields& fields,
                             std::optional<double> dt_override = std::nullopt);
WireConfig load_wire_config(const std::string& path, std::optional<double> dt_override = std::nullopt);

/// --relay TOPIC@DIRECTION[:TYPE]: adds a relay (to the default ones when the configuration has none yet);
/// an existing topic and direction is kept (its type replaced when TYPE is given).
void add_relay_option(WireConfig& config, std::string_view text);
/// --impair TOPIC[@DIRECTION]:SETTINGS: applies SETTINGS to that relay (adding it when it is one of the
/// default relays and the configuration has no relays yet). The direction may be left out when the topic is
/// relayed in one direction only.
void apply_impair_option(WireConfig& config, std::string_view text);

}  // namespace ntvarm::wire
