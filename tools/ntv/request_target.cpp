#include "request_target.hpp"

#include <CLI/CLI.hpp>

#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/saturating_seconds.hpp"
#include "request_client.hpp"

namespace ntvarm::cli {

std::uint32_t RequestOptions::domain_id() const {
  return domain >= 0 ? static_cast<std::uint32_t>(domain) : domain_from_environment(0);
}

std::chrono::nanoseconds RequestOptions::timeout_ns() const { return node::seconds_to_ns(timeout); }

void add_request_options(CLI::App& verb, RequestOptions& o, const std::string& node) {
  verb.add_option("--domain", o.domain, "DDS domain id (default: NTVARM_DOMAIN_ID or 0)");
  verb.add_option("--timeout", o.timeout, "seconds to wait for the " + node + " and for its answer")
      ->capture_default_str();
  verb.add_option("--request-id", o.request_id, "request id (default: from the clock)");
  verb.add_option("--run-id", o.run_id,
                  "the run whose " + node + " to ask (needed when several share the domain)")
      ->check(CLI::Validator(check_run_id, "RUN_ID"));
  verb.add_flag("--no-loopback", o.no_loopback, "use Cyclone's default network configuration");
}

std::optional<RequestTarget> find_request_target(const RequestOptions& o, const PeerQuery& query,
                                                 const char* tool) {
  const std::uint64_t id = o.request_id ? o.request_id : fresh_request_id();
  transport::Participant participant = transport::node_participant(o.domain_id(), !o.no_loopback);
  std::optional<node::Peer> peer = find_peer(participant, query, o.timeout_ns(), tool);
  if (!peer) return std::nullopt;
  return RequestTarget{std::move(participant), std::move(*peer), id};
}

}  // namespace ntvarm::cli
