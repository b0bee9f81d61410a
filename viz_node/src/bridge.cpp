#include "ntvarm/viz/bridge.hpp"

#include <algorithm>
#include <chrono>
#include <type_traits>

namespace ntvarm::viz {

namespace {
constexpr std::uint16_t kPolicyViolation = 1008;  // RFC 6455 close code
}

Bridge::Bridge(ClientSink& sink, BridgeOptions options, PublishHandler on_publish)
    : sink_(sink),
      options_(std::move(options)),
      on_publish_(std::move(on_publish)),
      session_id_(static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count())) {}

bool Bridge::send_control(ClientId client, const std::string& text) {
  if (sink_.buffered_bytes(client) > 4 * options_.max_queued_bytes) {
    ++counters_.closed_slow;
    sink_.close(client, kPolicyViolation, "client does not read");
    return false;
  }
  return sink_.send_text(client, text);
}

void Bridge::on_open(ClientId client) {
  ++counters_.connections;
  sessions_[client] = Session{};
  std::vector<std::string> capabilities;
  if (!options_.publishable_topics.empty()) capabilities.push_back("clientPublish");
  send_control(client, server_info_json(options_.name, capabilities, {"json", "cdr"}, options_.metadata,
                                        std::to_string(session_id_)));
  if (!channels_.empty()) send_control(client, advertise_json(channels_));
}

void Bridge::on_close(ClientId client) {
  const auto it = sessions_.find(client);
  if (it == sessions_.end()) return;
  ++counters_.disconnections;
  for (const auto& [channel, sub] : it->second.subscription_of_channel) subscribers_[channel].erase(client);
  sessions_.erase(it);
}

void Bridge::on_text(ClientId client, const std::string& text) {
  const auto it = sessions_.find(client);
  if (it == sessions_.end()) return;
  std::string error;
  const std::optional<ClientTextMessage> m = parse_client_text(text, error);
  if (!m) {
    ++counters_.malformed;
    send_status(client, StatusLevel::error, "malformed message: " + error);
    return;
  }
  handle(client, it->second, *m);
}

void Bridge::handle(ClientId client, Session& s, const ClientTextMessage& m) {
  std::visit(
      [&](const auto& msg) {
        using T = std::decay_t<decltype(msg)>;
        if constexpr (std::is_same_v<T, Subscribe>) {
          for (const auto& [sub, channel] : msg.subscriptions) {
            const bool known = std::any_of(channels_.begin(), channels_.end(),
                                           [&](const ChannelInfo& c) { return c.id == channel; });
            if (!known || s.channel_of_subscription.count(sub) || s.subscription_of_channel.count(channel)) {
              ++counters_.bad_ids;
              send_status(client, StatusLevel::warning,
                          !known ? "subscribe: no channel " + std::to_string(channel)
                                 : "subscribe: subscription " + std::to_string(sub) + " or channel " +
                                       std::to_string(channel) + " already in use");
              continue;
            }
            s.channel_of_subscription[sub] = channel;
            s.subscription_of_channel[channel] = sub;
            subscribers_[channel].insert(client);
            if (const auto l = latched_.find(channel); l != latched_.end() && l->second.set)
              send_message(client, s, channel, l->second.timestamp_ns, l->second.payload);
          }
        } else if constexpr (std::is_same_v<T, Unsubscribe>) {
          for (const std::uint32_t sub : msg.subscription_ids) {
            const auto it = s.channel_of_subscription.find(sub);
            if (it == s.channel_of_subscription.end()) {
              ++counters_.bad_ids;
              send_status(client, StatusLevel::warning,
                          "unsubscribe: no subscription " + std::to_string(sub));
              continue;
            }
            subscribers_[it->second].erase(client);
            s.subscription_of_channel.erase(it->second);
            s.channel_of_subscription.erase(it);
          }
        } else if constexpr (std::is_same_v<T, ClientAdvertise>) {
          for (const ClientChannel& c : msg.channels) {
            std::string why;
            if (options_.publishable_topics.count(c.topic) == 0) {
              why = "clients may not publish on '" + c.topic + "'";
            } else if (c.encoding != "json" && c.encoding != "cdr") {
              why = "encoding '" + c.encoding + "' is not json or cdr";
            } else if (s.advertised.count(c.id)) {
              why = "client channel " + std::to_string(c.id) + " is already advertised";
            }
            if (!why.empty()) {
              ++counters_.refused_publishes;
              send_status(client, StatusLevel::error, "advertise: " + why);
              continue;
            }
            s.advertised[c.id] = c;
          }
        } else if constexpr (std::is_same_v<T, ClientUnadvertise>) {
          for (const std::uint32_t id : msg.channel_ids) {
            if (s.advertised.erase(id) == 0) {
              ++counters_.bad_ids;
              send_status(client, StatusLevel::warning,
                          "unadvertise: no client channel " + std::to_string(id));
            }
          }
        } else {
          ++counters_.unknown_ops;
          send_status(client, StatusLevel::error, "unsupported op '" + msg.op + "'");
        }
      },
      m);
}

void Bridge::on_binary(ClientId client, std::span<const std::uint8_t> frame) {
  const auto it = sessions_.find(client);
  if (it == sessions_.end()) return;
  std::string error;
  const std::optional<ClientMessageData> m = parse_client_binary(frame, error);
  if (!m) {
    ++counters_.malformed;
    send_status(client, StatusLevel::error, "malformed binary message: " + error);
    return;
  }
  const auto channel = it->second.advertised.find(m->channel_id);
  if (channel == it->second.advertised.end()) {
    ++counters_.bad_ids;
    send_status(
        client, StatusLevel::error,
        "message on client channel " + std::to_string(m->channel_id) + ", which it did not advertise");
    return;
  }
  ++counters_.publishes;
  const std::string refusal = on_publish_ ? on_publish_(client, channel->second, m->payload) : "not handled";
  if (!refusal.empty()) {
    ++counters_.refused_publishes;
    send_status(client, StatusLevel::error, channel->second.topic + ": " + refusal);
  }
}

std::uint32_t Bridge::add_channel(ChannelInfo channel) {
  channel.id = static_cast<std::uint32_t>(channels_.size() + 1);
  channels_.push_back(channel);
  const std::string text = advertise_json(std::span<const ChannelInfo>(&channels_.back(), 1));
  for (const auto& [client, session] : sessions_) send_control(client, text);
  return channel.id;
}

bool Bridge::has_subscribers(std::uint32_t channel_id) const {
  const auto it = subscribers_.find(channel_id);
  return it != subscribers_.end() && !it->second.empty();
}

void Bridge::set_latched(std::uint32_t channel_id) { latched_[channel_id]; }

void Bridge::publish(std::uint32_t channel_id, std::uint64_t timestamp_ns,
                     std::span<const std::uint8_t> payload) {
  if (const auto l = latched_.find(channel_id); l != latched_.end()) {
    l->second = {timestamp_ns, std::vector<std::uint8_t>(payload.begin(), payload.end()), true};
  }
  const auto subs = subscribers_.find(channel_id);
  if (subs == subscribers_.end()) return;
  for (const ClientId client : subs->second)
    send_message(client, sessions_.at(client), channel_id, timestamp_ns, payload);
}

void Bridge::send_message(ClientId client, Session& s, std::uint32_t channel_id, std::uint64_t timestamp_ns,
                          std::span<const std::uint8_t> payload) {
  // A client with nothing queued always gets the message, however large (a robot description may exceed a
  // small bound); past that, what would overfill its queue is dropped for it alone. A latched channel's
  // messages (statuses: rare, small, and what a viewer shows until the next one) get the room of control
  // messages: a lagging client still learns that the controller switched.
  const std::size_t queued = sink_.buffered_bytes(client);
  const std::size_t bound =
      latched_.count(channel_id) ? 4 * options_.max_queued_bytes : options_.max_queued_bytes;
  if (queued > 0 && queued + payload.size() > bound) {
    ++counters_.dropped_slow;
    if (s.dropped == 0) ++counters_.clients_with_drops;
    counters_.max_client_drops = std::max(counters_.max_client_drops, ++s.dropped);
    return;
  }
  message_data_frame(s.subscription_of_channel.at(channel_id), timestamp_ns, payload, frame_);
  if (sink_.send_binary(client, frame_)) {
    ++counters_.forwarded;
    counters_.forwarded_bytes += frame_.size();
  }
}

void Bridge::send_status(ClientId client, StatusLevel level, const std::string& message) {
  send_control(client, status_json(level, message));
}

void Bridge::send_status_all(StatusLevel level, const std::string& message) {
  const std::string text = status_json(level, message);
  for (const auto& [client, session] : sessions_) send_control(client, text);
}

}  // namespace ntvarm::viz
