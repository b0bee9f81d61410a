// Where a request verb (ntv switch, sim, wire set) sends its request: the options they share, and the node
// found on the domain by the identity its NodeStatus announces (peer_lookup.hpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/transport/participant.hpp"
#include "peer_lookup.hpp"

namespace CLI {
class App;
}

namespace ntvarm::cli {

struct RequestOptions {
  int domain = -1;               // -1: NTVARM_DOMAIN_ID, else 0
  double timeout = 10.0;         // [s]
  std::uint64_t request_id = 0;  // 0: fresh_request_id()
  bool no_loopback = false;
  std::string run_id;  // empty: the one run that has such a node

  std::uint32_t domain_id() const;
  std::chrono::nanoseconds timeout_ns() const;
};

struct RequestTarget {
  transport::Participant participant;  // in the node's run
  node::Peer peer;
  std::uint64_t request_id = 0;
};

/// Adds --domain, --timeout, --request-id, --run-id and --no-loopback to a request verb; `node` names what it
/// asks ("plant", "controller") in the help texts.
void add_request_options(CLI::App& verb, RequestOptions& o, const std::string& node);

/// Joins the domain and waits up to the timeout for the node `query` names; empty, after saying why on
/// stderr, when there is none or it is ambiguous.
std::optional<RequestTarget> find_request_target(const RequestOptions& o, const PeerQuery& query,
                                                 const char* tool);

}  // namespace ntvarm::cli
