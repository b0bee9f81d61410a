// Steering from a client: a ControllerSelect or WireControl a client publishes (clientPublish, encoding json
// or cdr) becomes the same DDS request `ntv switch` / `ntv wire set` writes, and the ControllerStatus /
// WireStatus that answers its request id is reported back to that client. A request without an id gets one
// from the clock. A WireControl is re-sent until answered (the wire node applies an id once); a
// ControllerSelect is written once, as `ntv switch` writes it. Each client may send a few requests per
// second; more are refused and counted.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/transport.hpp"
#include "ntvarm/viz/foxglove_protocol.hpp"
#include "ntvarm/viz/ws_server.hpp"

namespace ntvarm::viz {

struct RequestCounters {
  std::uint64_t sent = 0;      // requests written to the bus (first writes)
  std::uint64_t resent = 0;    // repeated writes of unanswered WireControls
  std::uint64_t answered = 0;  // answers seen for them (accepted or refused)
  std::uint64_t timed_out = 0;
  std::uint64_t refused = 0;  // malformed, out of bounds, or over the rate limit (never written)
};

// What to tell a client about one of its requests.
struct RequestReport {
  ClientId client;
  StatusLevel level;
  std::string message;
};

class ControlRequests {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ControlRequests(const transport::Participant& participant,
                           std::chrono::milliseconds answer_timeout = std::chrono::seconds(10));

  static std::vector<std::string> topics();  // the request topics clients may publish on

  // Decodes, checks and writes one client message; returns why it was refused (empty: written).
  std::string handle(ClientId client, const ClientChannel& channel, std::span<const std::uint8_t> payload,
                     Clock::time_point now);
  // The answers on the bus, and what to report for them.
  std::vector<RequestReport> on_controller_status(const msg::ControllerStatus& status);
  std::vector<RequestReport> on_wire_status(const msg::WireStatus& status);
  // Re-sends and expires pending requests.
  std::vector<RequestReport> tick(Clock::time_point now);

  const RequestCounters& counters() const { return counters_; }

 private:
  struct Pending {
    ClientId client;
    bool wire;
    std::string what;
    Clock::time_point next_send;
    Clock::time_point deadline;
    transport::Sample<msg::WireControl> wire_request;
  };
  std::string select_from(const ClientChannel& c, std::span<const std::uint8_t> payload,
                          transport::Sample<msg::ControllerSelect>& out);
  std::string wire_from(const ClientChannel& c, std::span<const std::uint8_t> payload,
                        transport::Sample<msg::WireControl>& out);
  bool rate_limited(ClientId client, Clock::time_point now);

  transport::Topic<msg::ControllerSelect> select_topic_;
  transport::Topic<msg::WireControl> wire_topic_;
  transport::Writer<msg::ControllerSelect> select_writer_;
  transport::Writer<msg::WireControl> wire_writer_;
  std::chrono::milliseconds answer_timeout_;
  std::map<std::uint64_t, Pending> pending_;                      // by request id
  std::map<ClientId, std::pair<Clock::time_point, int>> window_;  // rate limit: window start, count
  RequestCounters counters_;
};

}  // namespace ntvarm::viz
