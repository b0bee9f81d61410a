#include "ntvarm/viz/control_requests.hpp"

#include <nlohmann/json.hpp>
#include <set>

namespace ntvarm::viz {

namespace tp = transport;
using nlohmann::json;

namespace {

constexpr int kRequestsPerSecond = 10;
constexpr auto kResendEvery = std::chrono::milliseconds(250);

std::uint64_t fresh_request_id() {
  return static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
}

// The JSON object of a client message, checked to carry no key outside `keys`; throws std::invalid_argument.
json json_object(std::span<const std::uint8_t> payload, const std::set<std::string>& keys) {
  const json j = json::parse(payload.begin(), payload.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) throw std::invalid_argument("the message is not a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (keys.count(key) == 0) throw std::invalid_argument("unknown field '" + key + "'");
  }
  return j;
}

template <typename T>
T unsigned_field(const json& j, const char* key, T fallback) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() > std::numeric_limits<T>::max())
    throw std::invalid_argument(std::string("'") + key + "' must be an unsigned integer in range");
  return it->get<T>();
}

std::string text_field(const json& j, const char* key, const std::string& fallback) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_string()) throw std::invalid_argument(std::string("'") + key + "' must be a string");
  return it->get<std::string>();
}

template <msg::Message T>
tp::Sample<T> from_cdr(std::span<const std::uint8_t> payload) {
  return tp::deserialize<T>(
      std::span<const std::byte>(reinterpret_cast<const std::byte*>(payload.data()), payload.size()));
}

}  // namespace

ControlRequests::ControlRequests(const tp::Participant& participant, std::chrono::milliseconds answer_timeout)
    : select_topic_(participant),
      wire_topic_(participant),
      select_writer_(participant, select_topic_, tp::QosProfile::reliable()),
      wire_writer_(participant, wire_topic_, tp::QosProfile::reliable()),
      answer_timeout_(answer_timeout) {}

std::vector<std::string> ControlRequests::topics() {
  return {std::string(msg::MessageTraits<msg::ControllerSelect>::default_topic),
          std::string(msg::MessageTraits<msg::WireControl>::default_topic)};
}

std::string ControlRequests::select_from(const ClientChannel& c, std::span<const std::uint8_t> payload,
                                         tp::Sample<msg::ControllerSelect>& out) {
  if (c.encoding == "cdr") {
    out = from_cdr<msg::ControllerSelect>(payload);
    if (tp::to_string_view(out->controller).empty()) throw std::invalid_argument("no controller named");
    return {};
  }
  const json j = json_object(payload, {"robot_id", "controller", "at_step", "blend_steps", "request_id"});
  const std::string name = text_field(j, "controller", "");
  if (name.empty()) throw std::invalid_argument("'controller' (the name of a hosted controller) is required");
  out->robot_id = unsigned_field<std::uint32_t>(j, "robot_id", 0);
  tp::assign_string(out->controller, name, "controller");
  out->at_step = unsigned_field<std::uint64_t>(j, "at_step", 0);
  out->blend_steps = unsigned_field<std::uint32_t>(j, "blend_steps", 0);
  out->request_id = unsigned_field<std::uint64_t>(j, "request_id", 0);
  return {};
}

std::string ControlRequests::wire_from(const ClientChannel& c, std::span<const std::uint8_t> payload,
                                       tp::Sample<msg::WireControl>& out) {
  if (c.encoding == "cdr") {
    out = from_cdr<msg::WireControl>(payload);
    return {};
  }
  const json j =
      json_object(payload, {"node", "request_id", "topic", "direction", "reset", "settings", "at_step"});
  tp::assign_string(out->node, text_field(j, "node", ""), "node");
  out->request_id = unsigned_field<std::uint64_t>(j, "request_id", 0);
  tp::assign_string(out->topic, text_field(j, "topic", "ntvarm/joint_state"), "topic");
  const std::string direction = text_field(j, "direction", "state");
  if (direction == "state" || direction == "WIRE_STATE") {
    out->direction = ntvarm_msg_WIRE_STATE;
  } else if (direction == "command" || direction == "WIRE_COMMAND") {
    out->direction = ntvarm_msg_WIRE_COMMAND;
  } else {
    throw std::invalid_argument("'direction' must be state or command");
  }
  if (const auto r = j.find("reset"); r != j.end()) {
    if (!r->is_boolean()) throw std::invalid_argument("'reset' must be true or false");
    out->reset = r->get<bool>();
  }
  tp::assign_string(out->settings, text_field(j, "settings", ""), "settings");
  out->at_step = unsigned_field<std::uint64_t>(j, "at_step", 0);
  return {};
}

bool ControlRequests::rate_limited(ClientId client, Clock::time_point now) {
  auto& [start, count] = window_[client];
  if (now - start >= std::chrono::seconds(1)) {
    start = now;
    count = 0;
  }
  return ++count > kRequestsPerSecond;
}

std::string ControlRequests::handle(ClientId client, const ClientChannel& channel,
                                    std::span<const std::uint8_t> payload, Clock::time_point now) {
  const bool wire = channel.topic == msg::MessageTraits<msg::WireControl>::default_topic;
  if (!wire && channel.topic != msg::MessageTraits<msg::ControllerSelect>::default_topic) {
    ++counters_.refused;
    return "not a request topic";
  }
  if (rate_limited(client, now)) {
    ++counters_.refused;
    return "more than " + std::to_string(kRequestsPerSecond) + " requests per second";
  }
  try {
    if (wire) {
      tp::Sample<msg::WireControl> c;
      wire_from(channel, payload, c);
      if (c->request_id == 0) c->request_id = fresh_request_id();
      if (pending_.count(c->request_id)) throw std::invalid_argument("request id already pending");
      wire_writer_.write(c);
      const std::string what = "wire request " + std::to_string(c->request_id) + " (" +
                               std::string(tp::to_string_view(c->topic)) + ": " +
                               std::string(tp::to_string_view(c->settings)) + ")";
      pending_.emplace(c->request_id,
                       Pending{client, true, what, now + kResendEvery, now + answer_timeout_, c});
    } else {
      tp::Sample<msg::ControllerSelect> s;
      select_from(channel, payload, s);
      if (s->request_id == 0) s->request_id = fresh_request_id();
      if (pending_.count(s->request_id)) throw std::invalid_argument("request id already pending");
      select_writer_.write(s);
      const std::string what = "switch request " + std::to_string(s->request_id) + " to '" +
                               std::string(tp::to_string_view(s->controller)) + "'";
      pending_.emplace(s->request_id,
                       Pending{client, false, what, Clock::time_point::max(), now + answer_timeout_, {}});
    }
  } catch (const std::exception& e) {
    ++counters_.refused;
    return e.what();
  }
  ++counters_.sent;
  return {};
}

std::vector<RequestReport> ControlRequests::on_controller_status(const msg::ControllerStatus& status) {
  std::vector<RequestReport> out;
  const auto it = pending_.find(status.last_request_id);
  if (it == pending_.end() || it->second.wire) return out;
  ++counters_.answered;
  out.push_back({it->second.client, status.last_request_accepted ? StatusLevel::info : StatusLevel::error,
                 std::string(status.last_request_accepted ? "accepted: " : "refused: ") + it->second.what +
                     "; active '" + std::string(tp::to_string_view(status.active)) +
                     "': " + std::string(tp::to_string_view(status.last_event))});
  pending_.erase(it);
  return out;
}

std::vector<RequestReport> ControlRequests::on_wire_status(const msg::WireStatus& status) {
  std::vector<RequestReport> out;
  const auto it = pending_.find(status.last_request_id);
  if (it == pending_.end() || !it->second.wire) return out;
  ++counters_.answered;
  out.push_back({it->second.client, status.last_request_accepted ? StatusLevel::info : StatusLevel::error,
                 std::string(status.last_request_accepted ? "accepted: " : "refused: ") + it->second.what +
                     ": " + std::string(tp::to_string_view(status.last_change))});
  pending_.erase(it);
  return out;
}

std::vector<RequestReport> ControlRequests::tick(Clock::time_point now) {
  std::vector<RequestReport> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    Pending& p = it->second;
    if (now >= p.deadline) {
      ++counters_.timed_out;
      out.push_back({p.client, StatusLevel::warning, "no answer to " + p.what});
      it = pending_.erase(it);
      continue;
    }
    if (p.wire && now >= p.next_send) {
      (void)wire_writer_.try_write(p.wire_request);
      ++counters_.resent;
      p.next_send = now + kResendEvery;
    }
    ++it;
  }
  return out;
}

}  // namespace ntvarm::viz
