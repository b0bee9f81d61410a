#include "ntvarm/viz/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

namespace ntvarm::viz {

using nlohmann::json;

namespace {

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint32_t read_u32_le(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// A field that must be an unsigned 32-bit integer; throws std::invalid_argument naming it.
std::uint32_t id_field(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() > 0xffffffffull) {
    throw std::invalid_argument(std::string("'") + key + "' must be an unsigned 32-bit integer");
  }
  return it->get<std::uint32_t>();
}

const json& array_field(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_array())
    throw std::invalid_argument(std::string("'") + key + "' must be an array");
  return *it;
}

std::string string_field(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string())
    throw std::invalid_argument(std::string("'") + key + "' must be a string");
  return it->get<std::string>();
}

std::vector<std::uint32_t> id_array(const json& object, const char* key) {
  std::vector<std::uint32_t> ids;
  for (const json& v : array_field(object, key)) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xffffffffull)
      throw std::invalid_argument(std::string("'") + key + "' must hold unsigned 32-bit integers");
    ids.push_back(v.get<std::uint32_t>());
  }
  return ids;
}

}  // namespace

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::vector<std::string>& supported_encodings,
                             const std::map<std::string, std::string>& metadata,
                             const std::string& session_id) {
  return json{{"op", "serverInfo"},           {"name", name},
              {"capabilities", capabilities}, {"supportedEncodings", supported_encodings},
              {"metadata", metadata},         {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(std::span<const ChannelInfo> channels) {
  json list = json::array();
  for (const ChannelInfo& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(std::span<const std::uint32_t> channel_ids) {
  return json{{"op", "unadvertise"},
              {"channelIds", std::vector<std::uint32_t>(channel_ids.begin(), channel_ids.end())}}
      .dump();
}

std::string status_json(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

void message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                        std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& frame) {
  frame.clear();
  frame.reserve(13 + payload.size());
  frame.push_back(0x01);
  put_le(frame, subscription_id, 4);
  put_le(frame, timestamp_ns, 8);
  frame.insert(frame.end(), payload.begin(), payload.end());
}

std::optional<ClientTextMessage> parse_client_text(const std::string& text, std::string& error) {
  // No exceptions from the parser (a hostile client sends a lot of bad JSON); a bad value is one `discarded`.
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    error = "not valid JSON";
    return std::nullopt;
  }
  if (!j.is_object()) {
    error = "not a JSON object";
    return std::nullopt;
  }
  const auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) {
    error = "no string field 'op'";
    return std::nullopt;
  }
  const std::string op = op_it->get<std::string>();
  try {
    if (op == "subscribe") {
      Subscribe s;
      for (const json& item : array_field(j, "subscriptions")) {
        if (!item.is_object()) throw std::invalid_argument("a subscription must be an object");
        s.subscriptions.emplace_back(id_field(item, "id"), id_field(item, "channelId"));
      }
      return s;
    }
    if (op == "unsubscribe") return Unsubscribe{id_array(j, "subscriptionIds")};
    if (op == "advertise") {
      ClientAdvertise a;
      for (const json& item : array_field(j, "channels")) {
        if (!item.is_object()) throw std::invalid_argument("a channel must be an object");
        a.channels.push_back(
            {id_field(item, "id"), string_field(item, "topic"), string_field(item, "encoding"),
             item.contains("schemaName") ? string_field(item, "schemaName") : std::string()});
      }
      return a;
    }
    if (op == "unadvertise") return ClientUnadvertise{id_array(j, "channelIds")};
  } catch (const std::exception& e) {
    error = op + ": " + e.what();
    return std::nullopt;
  }
  return UnsupportedOp{op};
}

std::optional<ClientMessageData> parse_client_binary(std::span<const std::uint8_t> frame,
                                                     std::string& error) {
  if (frame.empty()) {
    error = "empty binary message";
    return std::nullopt;
  }
  if (frame[0] != 0x01) {
    error = "unknown binary opcode " + std::to_string(frame[0]);
    return std::nullopt;
  }
  if (frame.size() < 5) {
    error = "client message data shorter than its 5-byte header";
    return std::nullopt;
  }
  return ClientMessageData{read_u32_le(frame.data() + 1), frame.subspan(5)};
}

}  // namespace ntvarm::viz
