#include "ntvarm/viz/run_finder.hpp"

#include <map>
#include <stdexcept>

namespace ntvarm::viz {

RunFinder::RunFinder(const transport::Participant& participant, std::chrono::milliseconds settle)
    : directory_(participant), waitset_(participant), domain_id_(participant.domain_id()), settle_(settle) {
  waitset_.attach(directory_.reader(), 1);
}

std::optional<FoundRun> RunFinder::poll(std::chrono::milliseconds timeout, Clock::time_point now) {
  waitset_.wait(timeout);
  for (const node::Peer& p : directory_.update()) {
    if (p.alive) {
      nodes_[{p.run_id, p.name}] = p;
      continue;
    }
    // This run's node of that name has no status writer left (the others of that name are not concerned).
    if (const auto it = nodes_.find({p.run_id, p.name}); it != nodes_.end()) it->second.alive = false;
  }
  std::map<std::string, std::vector<std::string>> runs;  // run id -> its ready nodes
  for (const auto& [key, peer] : nodes_) {
    if (peer.ready()) runs[peer.run_id].push_back(node::describe(peer));
  }
  if (runs.empty()) {
    first_seen_.reset();
    return std::nullopt;
  }
  if (runs.size() > 1) {
    std::string list;
    for (const auto& [run, nodes] : runs) {
      list += (list.empty() ? "" : "; ") + (run.empty() ? std::string("no run id") : "run " + run) + ": ";
      for (std::size_t i = 0; i < nodes.size(); ++i) list += (i ? ", " : "") + nodes[i];
    }
    throw std::runtime_error("nodes of several runs are on domain " + std::to_string(domain_id_) + " (" +
                             list + "): say which to watch with --run-id");
  }
  if (!first_seen_) first_seen_ = now;
  if (now - *first_seen_ < settle_) return std::nullopt;
  return FoundRun{runs.begin()->first, runs.begin()->second};
}

}  // namespace ntvarm::viz
