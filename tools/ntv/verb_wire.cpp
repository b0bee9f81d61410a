// ntv wire set [RELAY] KEY=VALUE... [--reset] [--at-step K] [--node NAME] [--timeout S]
// ntv wire show [--node NAME] [--topic T] [--json] [--timeout S]
// `set` sends a WireControl to the wire node(s) and waits for the WireStatus answering it (exit 0: applied or
// scheduled; 1: refused; 3: no wire node or no answer). RELAY is `state` (ntvarm/joint_state@state),
// `command` (ntvarm/joint_command@command) or TOPIC@DIRECTION; the keys are wire_node's impairment settings
// (`wire_node --help`). `show` prints the latest WireStatus of every relay (latched), as a table or JSON.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/transport/transport.hpp"
#include "ntvarm/wire/impairment_settings.hpp"
#include "ntvarm/wire/wire_config.hpp"
#include "peer_lookup.hpp"
#include "request_client.hpp"
#include "request_target.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {

namespace {

namespace tp = ntvarm::transport;
using Clock = std::chrono::steady_clock;

struct WireOptions {
  std::vector<std::string> words;  // [RELAY] KEY=VALUE...
  std::string node;
  std::string topic;
  std::string direction;
  bool reset = false;
  std::uint64_t at_step = 0;
  bool json = false;
  RequestOptions request;  // show: its domain, run and timeout
};

wire::Direction from_message(msg::WireDirection d) {
  return d == ntvarm_msg_WIRE_STATE ? wire::Direction::state : wire::Direction::command;
}

wire::Distribution from_message(msg::WireDistribution d) {
  return d == ntvarm_msg_WIRE_UNIFORM ? wire::Distribution::uniform : wire::Distribution::normal;
}

std::string settings_text(const msg::WireImpairment& m) {
  wire::ImpairmentSettings s;
  s.delay = {m.delay, m.jitter, from_message(m.delay_distribution)};
  s.loss = m.loss;
  s.burst = {m.burst_enter, m.burst_exit, m.burst_loss_good, m.burst_loss_bad};
  s.duplicate = m.duplicate;
  s.reorder = {m.reorder, m.reorder_gap};
  s.noise = {m.noise_q, m.noise_qd, from_message(m.noise_distribution)};
  s.rate = {m.rate, m.rate_burst};
  return s.to_text();
}

// The relay a `set` addresses: the first word when it is not KEY=VALUE, else --topic/--direction.
void resolve_relay(WireOptions& o, std::vector<std::string>& settings) {
  settings = o.words;
  if (!settings.empty() && settings.front().find('=') == std::string::npos) {
    const std::string relay = settings.front();
    settings.erase(settings.begin());
    const auto at = relay.find('@');
    if (at != std::string::npos) {
      o.topic = relay.substr(0, at);
      o.direction = relay.substr(at + 1);
    } else if (relay == "state" || relay == "command") {
      o.direction = relay;
    } else {
      o.topic = relay;
    }
  }
  const std::string state_topic(msg::MessageTraits<msg::JointState>::default_topic);
  const std::string command_topic(msg::MessageTraits<msg::JointCommand>::default_topic);
  if (o.direction.empty()) {
    if (o.topic == state_topic) o.direction = "state";
    if (o.topic == command_topic) o.direction = "command";
  }
  if (o.direction.empty()) {
    throw std::invalid_argument(
        "say which relay: state, command, TOPIC@DIRECTION, or --topic and --direction");
  }
  wire::parse_direction(o.direction);
  if (o.topic.empty()) o.topic = o.direction == "state" ? state_topic : command_topic;
}

int run_set(WireOptions o) {
  std::vector<std::string> settings;
  resolve_relay(o, settings);
  std::string text;
  for (const auto& s : settings) text += (text.empty() ? "" : ",") + s;
  if (text.empty() && !o.reset) throw std::invalid_argument("no settings given (KEY=VALUE ..., or --reset)");
  // Checked here too, so a typo is reported without a round trip (the node checks again against the relay).
  wire::ImpairmentSettings check;
  wire::apply_settings(check, text, 1e-3);
  // The wire node by its announced identity (its run's partition is where the request goes).
  std::optional<RequestTarget> target =
      find_request_target(o.request, {"wire", std::nullopt, o.node, o.request.run_id}, "ntv wire");
  if (!target) return 3;
  const std::uint64_t id = target->request_id;
  RequestClient<msg::WireControl, msg::WireStatus> client(target->participant, tp::QosProfile::latched(64),
                                                          std::chrono::milliseconds(250));
  const auto deadline = Clock::now() + o.request.timeout_ns();
  tp::Sample<msg::WireControl> c;
  tp::assign_string(c->node, o.node, "node");
  c->request_id = id;
  tp::assign_string(c->topic, o.topic, "topic");
  c->direction = o.direction == "state" ? ntvarm_msg_WIRE_STATE : ntvarm_msg_WIRE_COMMAND;
  c->reset = o.reset;
  tp::assign_string(c->settings, text, "settings");
  c->at_step = o.at_step;
  // The node applies a request id once and answers every copy with its first verdict.
  const std::optional<int> result =
      client.ask(c, deadline, [&](const msg::WireStatus& s) -> std::optional<int> {
        if (s.last_request_id != id) return std::nullopt;
        std::string_view change = tp::to_string_view(s.last_change);
        if (change.starts_with("refused: ")) change.remove_prefix(9);
        std::printf("%s: %s %s@%s: %.*s\n", s.last_request_accepted ? "accepted" : "refused",
                    std::string(tp::to_string_view(s.node)).c_str(),
                    std::string(tp::to_string_view(s.topic)).c_str(),
                    wire::to_string(from_message(s.direction)).c_str(), static_cast<int>(change.size()),
                    change.data());
        return s.last_request_accepted ? 0 : 1;
      });
  if (result) return *result;
  std::fprintf(stderr, "ntv wire: no answer to request %llu within %g s\n",
               static_cast<unsigned long long>(id), o.request.timeout);
  return 3;
}

int run_show(const WireOptions& o) {
  const RequestOptions& r = o.request;
  tp::Participant participant = tp::node_participant(r.domain_id(), !r.no_loopback);
  if (!find_peer(participant, {"wire", std::nullopt, o.node, r.run_id}, r.timeout_ns(), "ntv wire")) return 3;
  tp::Topic<msg::WireStatus> status_topic(participant);
  tp::Reader<msg::WireStatus> reader(participant, status_topic, tp::QosProfile::latched());
  tp::WaitSet waitset(participant);
  waitset.attach(reader, 1);
  // Latched: every relay's last status arrives once the wire node is discovered; collect for the timeout.
  std::map<std::tuple<std::string, std::string, int>, tp::Sample<msg::WireStatus>> latest;
  const auto deadline = Clock::now() + r.timeout_ns();
  while (Clock::now() < deadline) {
    reader.take_each([&](const msg::WireStatus& s, const tp::SampleInfo&) {
      if (!s.relaying) return;
      const std::string node(tp::to_string_view(s.node)), topic(tp::to_string_view(s.topic));
      if ((!o.node.empty() && node != o.node) || (!o.topic.empty() && topic != o.topic)) return;
      latest.insert_or_assign({node, topic, static_cast<int>(s.direction)}, tp::Sample<msg::WireStatus>(s));
    });
    waitset.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
  }
  if (latest.empty()) {
    std::fprintf(stderr, "ntv wire: no wire status on domain %u within %g s\n", r.domain_id(), r.timeout);
    return 3;
  }
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& [key, sample] : latest) {
    const msg::WireStatus& s = *sample;
    const std::string direction = wire::to_string(from_message(s.direction));
    if (o.json) {
      nlohmann::ordered_json j;
      j["node"] = std::get<0>(key);
      j["topic"] = std::get<1>(key);
      j["direction"] = direction;
      j["input"] = std::string(tp::to_string_view(s.input_topic));
      j["output"] = std::string(tp::to_string_view(s.output_topic));
      j["type"] = std::string(tp::to_string_view(s.type_name));
      j["mode"] = s.mode == ntvarm_msg_LOCKSTEP ? "lockstep" : "realtime";
      j["step"] = s.step;
      j["received"] = s.received;
      j["forwarded"] = s.forwarded;
      j["dropped"] = s.dropped;
      j["duplicated"] = s.duplicated;
      j["reordered"] = s.reordered;
      j["delayed"] = s.delayed;
      j["noised"] = s.noised;
      j["rate_limited"] = s.rate_limited;
      j["held"] = s.held;
      j["superseded"] = s.superseded;
      j["impairments"] = settings_text(s.active);
      j["changes"] = s.change_count;
      j["last_request_id"] = s.last_request_id;
      j["last_request_accepted"] = static_cast<bool>(s.last_request_accepted);
      j["last_change"] = std::string(tp::to_string_view(s.last_change));
      list.push_back(std::move(j));
    } else {
      std::printf("%s %s@%s (%s -> %s, %s, %s) step %llu\n  impairments: %s\n", std::get<0>(key).c_str(),
                  std::get<1>(key).c_str(), direction.c_str(),
                  std::string(tp::to_string_view(s.input_topic)).c_str(),
                  std::string(tp::to_string_view(s.output_topic)).c_str(),
                  std::string(tp::to_string_view(s.type_name)).c_str(),
                  s.mode == ntvarm_msg_LOCKSTEP ? "lockstep" : "realtime",
                  static_cast<unsigned long long>(s.step), settings_text(s.active).c_str());
      std::printf(
          "  received %llu  forwarded %llu  dropped %llu  duplicated %llu  reordered %llu  delayed %llu  "
          "noised %llu"
          "  rate-limited %llu  held %llu  superseded %llu\n  changes %u, last: %s\n",
          static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.forwarded),
          static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.duplicated),
          static_cast<unsigned long long>(s.reordered), static_cast<unsigned long long>(s.delayed),
          static_cast<unsigned long long>(s.noised), static_cast<unsigned long long>(s.rate_limited),
          static_cast<unsigned long long>(s.held), static_cast<unsigned long long>(s.superseded),
          s.change_count, std::string(tp::to_string_view(s.last_change)).c_str());
    }
  }
  // The strings come off the bus: a byte that is not UTF-8 is replaced, not refused.
  if (o.json) {
    std::printf("%s\n", list.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  }
  return 0;
}

void add_common(CLI::App* sub, WireOptions& o) {
  sub->add_option("--node", o.node, "the wire node's name (default: every wire node)");
  sub->add_option("--domain", o.request.domain, "DDS domain id (default: NTVARM_DOMAIN_ID or 0)");
  sub->add_flag("--no-loopback", o.request.no_loopback, "use Cyclone's default network configuration");
  sub->add_option("--run-id", o.request.run_id,
                  "the run whose wire node to address (needed when several share it)")
      ->check(CLI::Validator(check_run_id, "RUN_ID"));
}

}  // namespace

Run add_wire_verb(CLI::App& app) {
  auto set = std::make_shared<WireOptions>();
  auto show = std::make_shared<WireOptions>();
  show->request.timeout = 1.5;
  CLI::App* wire = app.add_subcommand("wire", "change or show the impairments of a running wire_node");
  wire->require_subcommand(1);
  CLI::App* s =
      wire->add_subcommand("set", "change the impairments of one relay (wire_node --help lists the keys)");
  s->add_option(
      "words", set->words,
      "[RELAY] KEY=VALUE...: RELAY is state, command or TOPIC@DIRECTION; e.g. state delay=2ms jitter=1ms");
  s->add_option("--topic", set->topic, "the relay's plant-side topic (default from the direction)");
  s->add_option("--direction", set->direction, "state or command (default from the topic)");
  s->add_flag("--reset", set->reset, "start from no impairment instead of the active settings");
  s->add_option("--at-step", set->at_step, "apply from the first input of this step on (0: at once)")
      ->capture_default_str();
  s->add_option("--request-id", set->request.request_id, "request id (default: from the clock)");
  s->add_option("--timeout", set->request.timeout, "seconds to wait for a wire node and its answer")
      ->capture_default_str();
  add_common(s, *set);
  CLI::App* v = wire->add_subcommand("show", "print the latest status of every relay");
  v->add_option("--topic", show->topic, "only relays of this topic");
  v->add_flag("--json", show->json, "one JSON array");
  v->add_option("--timeout", show->request.timeout, "seconds to collect statuses")->capture_default_str();
  add_common(v, *show);
  return [=] { return s->parsed() ? run_set(*set) : run_show(*show); };
}

}  // namespace ntvarm::cli
