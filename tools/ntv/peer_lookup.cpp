#include "peer_lookup.hpp"

#include <cstdio>
#include <set>
#include <vector>

namespace ntvarm::cli {

std::optional<node::Peer> find_peer(transport::Participant& participant, const PeerQuery& q,
                                    std::chrono::nanoseconds timeout, const char* tool) {
  node::PeerDirectory directory(participant);
  std::vector<node::Peer> found;
  const auto matching = [&] {
    found.clear();
    for (const auto& [key, p] : directory.peers()) {
      if (!p.ready() || p.role != q.role) continue;
      if (q.robot_id && p.robot_id != *q.robot_id) continue;
      if (!q.name.empty() && p.name != q.name) continue;
      if (!q.run_id.empty() && p.run_id != q.run_id) continue;
      found.push_back(p);
    }
    return !found.empty();
  };
  // A short extra look once one is found: a second run's node would make the choice ambiguous.
  if (directory.wait(matching, timeout)) directory.wait([] { return false; }, std::chrono::milliseconds(200));
  matching();
  if (found.empty()) {
    std::string seen;
    for (const auto& [key, p] : directory.peers()) seen += (seen.empty() ? "" : ", ") + node::describe(p);
    std::fprintf(stderr, "%s: no ready %s node%s%s on domain %u within %g s (nodes seen: %s)\n", tool,
                 q.role.c_str(), q.robot_id ? (" for robot " + std::to_string(*q.robot_id)).c_str() : "",
                 q.run_id.empty() ? "" : (" in run " + q.run_id).c_str(), participant.domain_id(),
                 std::chrono::duration<double>(timeout).count(), seen.empty() ? "none" : seen.c_str());
    return std::nullopt;
  }
  std::set<std::string> runs;
  for (const auto& p : found) runs.insert(p.run_id);
  if (runs.size() > 1) {
    std::string list;
    for (const auto& p : found) list += (list.empty() ? "" : ", ") + node::describe(p);
    std::fprintf(stderr, "%s: several runs have a %s node (%s): say which with --run-id\n", tool,
                 q.role.c_str(), list.c_str());
    return std::nullopt;
  }
  participant.set_run_partition(transport::run_partition(found.front().run_id));
  return found.front();
}

}  // namespace ntvarm::cli
