// Which run a viewer started without --run-id watches. A launched run keeps its loop traffic in a DDS
// partition of its own (its run id); its nodes announce themselves, with that id, on NodeStatus in the
// default partition, which every participant sees. The viewer takes the run of the ready nodes it sees; nodes
// started by hand (no run id) are the default partition's run. When ready nodes of several runs are on the
// domain it cannot choose, and says which runs they are. Two runs' nodes have the same names (NodeStatus's
// key), so each status is kept by run and name as it arrives, not by name alone.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/waitset.hpp"

namespace ntvarm::viz {

struct FoundRun {
  std::string run_id;              // empty: nodes without a run id (the default partition)
  std::vector<std::string> nodes;  // its ready nodes, as node::describe() names them
};

class RunFinder {
 public:
  using Clock = std::chrono::steady_clock;

  // `settle`: how long after the first ready node another run's node may still turn up and make the choice
  // ambiguous (NodeStatus is latched: every node already on the domain arrives within discovery's first
  // exchanges).
  explicit RunFinder(const transport::Participant& participant,
                     std::chrono::milliseconds settle = std::chrono::milliseconds(300));

  // Takes what arrived, waiting up to `timeout` for it; returns the run once ready nodes have been seen for
  // `settle` (by `now`) and all belong to one run. Throws std::runtime_error naming the runs when ready nodes
  // of several runs are on the domain.
  std::optional<FoundRun> poll(std::chrono::milliseconds timeout, Clock::time_point now);

 private:
  node::PeerDirectory directory_;
  transport::WaitSet waitset_;
  std::map<std::pair<std::string, std::string>, node::Peer> nodes_;  // by (run id, node name)
  std::uint32_t domain_id_;
  std::chrono::milliseconds settle_;
  std::optional<Clock::time_point> first_seen_;
};

}  // namespace ntvarm::viz
