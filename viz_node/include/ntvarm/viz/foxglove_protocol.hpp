// The Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1, foxglove/ws-protocol docs/spec.md):
// the messages this server sends, and the client messages it understands, as values. Pure: no I/O.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace ntvarm::viz {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

// A channel the server advertises (one per topic, plus the derived ones).
struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;         // "cdr" (raw DDS samples) or "json" (derived channels)
  std::string schema_name;      // "ntvarm::msg::JointState", "foxglove.FrameTransforms", ...
  std::string schema;           // the IDL text (omgidl) or a JSON schema (jsonschema)
  std::string schema_encoding;  // "omgidl" or "jsonschema"
};

// A channel a client advertised for publishing (clientAdvertise).
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};

enum class StatusLevel { info = 0, warning = 1, error = 2 };

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::vector<std::string>& supported_encodings,
                             const std::map<std::string, std::string>& metadata,
                             const std::string& session_id);
std::string advertise_json(std::span<const ChannelInfo> channels);
std::string unadvertise_json(std::span<const std::uint32_t> channel_ids);
std::string status_json(StatusLevel level, const std::string& message);

// Binary Message Data (server -> client): opcode 0x01, subscription id (u32 LE), receive time in ns (u64
// LE), payload. Written into `frame` (reused).
void message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                        std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& frame);

// Client text messages.
struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
// A well-formed message whose op this server does not implement (getParameters, ...).
struct UnsupportedOp {
  std::string op;
};
using ClientTextMessage =
    std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, UnsupportedOp>;

// Parses a client text message; std::nullopt with `error` set when it is not a JSON object with a string
// `op` and the fields that op needs (ids must be unsigned 32-bit integers).
std::optional<ClientTextMessage> parse_client_text(const std::string& text, std::string& error);

// Binary Client Message Data: opcode 0x01, client channel id (u32 LE), payload.
struct ClientMessageData {
  std::uint32_t channel_id = 0;
  std::span<const std::uint8_t> payload;
};
// std::nullopt with `error` set for an unknown opcode or a frame shorter than its header.
std::optional<ClientMessageData> parse_client_binary(std::span<const std::uint8_t> frame, std::string& error);

}  // namespace ntvarm::viz
