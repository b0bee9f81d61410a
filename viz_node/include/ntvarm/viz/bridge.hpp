// The Foxglove protocol sessions of the connected clients: what each subscribed to and advertised, and the
// fan-out of every message to the clients that subscribed to its channel. Used from one thread (the
// server's); knows nothing of sockets (a ClientSink sends) or of DDS (channels and messages come in).
//
// A client can only cost itself: a message that would take a client's send queue past max_queued_bytes is
// dropped for that client and counted (a latched channel's, four times that), text messages past four times
// that close its connection, and bad
// input (malformed JSON, unknown ops, unknown ids, frames that do not parse) is answered with a status
// message and counted, never acted on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "ntvarm/viz/foxglove_protocol.hpp"
#include "ntvarm/viz/ws_server.hpp"

namespace ntvarm::viz {

class ClientSink {
 public:
  virtual ~ClientSink() = default;
  virtual bool send_text(ClientId client, const std::string& text) = 0;
  virtual bool send_binary(ClientId client, std::span<const std::uint8_t> frame) = 0;
  virtual std::size_t buffered_bytes(ClientId client) const = 0;
  virtual void close(ClientId client, std::uint16_t code, const std::string& reason) = 0;
};

struct BridgeOptions {
  std::string name = "ntvarm viz_node";
  std::map<std::string, std::string> metadata;  // serverInfo metadata (robot, hosted controllers, ...)
  std::size_t max_queued_bytes = 1u << 20;      // per client
  std::set<std::string> publishable_topics;     // topics a client may advertise (clientPublish)
};

struct BridgeCounters {
  std::uint64_t connections = 0;
  std::uint64_t disconnections = 0;
  std::uint64_t forwarded = 0;  // message data frames sent
  std::uint64_t forwarded_bytes = 0;
  std::uint64_t dropped_slow = 0;        // message data frames dropped for a client with a full queue
  std::uint64_t closed_slow = 0;         // clients closed because not even control messages fit
  std::uint64_t malformed = 0;           // text or binary client messages that do not parse
  std::uint64_t unknown_ops = 0;         // well-formed ops this server does not implement
  std::uint64_t bad_ids = 0;             // subscribe/unsubscribe/publish naming an unknown or reused id
  std::uint64_t publishes = 0;           // client messages handed to the publish handler
  std::uint64_t refused_publishes = 0;   // advertisements or messages refused (topic, encoding, content)
  std::uint64_t max_client_drops = 0;    // the most frames dropped for one client
  std::uint64_t clients_with_drops = 0;  // clients that had at least one frame dropped
};

// Handles a client's message on one of its advertised channels; returns an empty string when accepted, else
// why it was refused (sent back as an error status).
using PublishHandler =
    std::function<std::string(ClientId, const ClientChannel&, std::span<const std::uint8_t> payload)>;

class Bridge {
 public:
  Bridge(ClientSink& sink, BridgeOptions options, PublishHandler on_publish);

  void on_open(ClientId client);
  void on_close(ClientId client);
  void on_text(ClientId client, const std::string& text);
  void on_binary(ClientId client, std::span<const std::uint8_t> frame);

  // Adds a channel (its id is assigned here) and advertises it to every client; returns the id.
  std::uint32_t add_channel(ChannelInfo channel);
  // A latched channel keeps its last message and sends it to each new subscriber (robot description,
  // status topics that change rarely).
  void set_latched(std::uint32_t channel_id);
  bool has_subscribers(std::uint32_t channel_id) const;
  // Sends a message of a channel to each client subscribed to it.
  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::span<const std::uint8_t> payload);
  void send_status(ClientId client, StatusLevel level, const std::string& message);
  void send_status_all(StatusLevel level, const std::string& message);
  // Changes a serverInfo metadata entry for the clients that connect from now on.
  void set_metadata(const std::string& key, std::string value) { options_.metadata[key] = std::move(value); }

  const BridgeCounters& counters() const { return counters_; }
  std::size_t clients() const { return sessions_.size(); }
  const std::vector<ChannelInfo>& channels() const { return channels_; }

 private:
  struct Session {
    std::map<std::uint32_t, std::uint32_t> channel_of_subscription;
    std::map<std::uint32_t, std::uint32_t> subscription_of_channel;
    std::map<std::uint32_t, ClientChannel> advertised;
    std::uint64_t dropped = 0;
  };

  bool send_control(ClientId client, const std::string& text);
  void send_message(ClientId client, Session& s, std::uint32_t channel_id, std::uint64_t timestamp_ns,
                    std::span<const std::uint8_t> payload);
  void handle(ClientId client, Session& s, const ClientTextMessage& m);

  ClientSink& sink_;
  BridgeOptions options_;
  PublishHandler on_publish_;
  std::vector<ChannelInfo> channels_;
  std::map<std::uint32_t, std::set<ClientId>> subscribers_;
  std::map<ClientId, Session> sessions_;
  struct Latched {
    std::uint64_t timestamp_ns = 0;
    std::vector<std::uint8_t> payload;
    bool set = false;
  };
  std::map<std::uint32_t, Latched> latched_;
  std::vector<std::uint8_t> frame_;
  std::uint64_t session_id_;
  BridgeCounters counters_;
};

}  // namespace ntvarm::viz
