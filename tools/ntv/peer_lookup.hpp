// How a tool finds the node it talks to: by the identity its NodeStatus announces (role, robot, run), never
// by a count of matched endpoints (an observer, a recorder say, matches first).
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/transport/participant.hpp"

namespace ntvarm::cli {

struct PeerQuery {
  std::string role;                       // "controller", "wire", ...
  std::optional<std::uint32_t> robot_id;  // empty: any robot
  std::string name;                       // empty: any name
  std::string run_id;                     // empty: the one run that has such a node
};

/// Waits (up to `timeout`) for a ready node matching `q`; on success puts `participant`'s later endpoints
/// into that node's run and returns it. Returns empty after printing why to stderr (none came, or several
/// runs have one and --run-id was not given).
std::optional<node::Peer> find_peer(transport::Participant& participant, const PeerQuery& q,
                                    std::chrono::nanoseconds timeout, const char* tool);

}  // namespace ntvarm::cli
