#include "ntvarm/node/peer_directory.hpp"

#include <algorithm>

namespace ntvarm::node {

namespace tp = ntvarm::transport;

tp::QosProfile node_status_qos() { return tp::QosProfile::latched().across_runs(); }

PeerDirectory::PeerDirectory(const tp::Participant& participant, bool check_names)
    : topic_(participant),
      reader_(participant, topic_, tp::QosProfile::latched(8).across_runs()),
      waitset_(participant) {
  waitset_.attach(reader_, 1);
  if (check_names) names_.emplace(participant);
}

std::vector<Peer> PeerDirectory::update() {
  std::vector<Peer> changed;
  // take(), not take_each(): the samples without data are the ones that say a status lost its writer.
  for (const tp::Received<msg::NodeStatus>& r : reader_.take()) {
    const msg::NodeStatus& s = r.data.get();
    const tp::SampleInfo& info = r.info;
    const std::string name(tp::to_string_view(s.node));
    const std::string run_id(tp::to_string_view(s.run_id));
    if (!info.valid_data) {
      // Only the key (node, run id): the status has no writer any more.
      if (info.instance_alive) continue;
      const auto it = peers_.find({run_id, name});
      if (it == peers_.end()) continue;
      it->second.alive = false;
      changed.push_back(it->second);
      continue;
    }
    if (names_ && names_->node_of(info.publication_handle) != name) {
      // A node's last status (FINISHED, say) may be taken only once its participant has gone: its writer
      // can no longer be checked, and DDS reports the instance's end on this sample, not on one of its own.
      const auto it = peers_.find({run_id, name});
      if (!info.instance_alive && it != peers_.end() && names_->node_of(info.publication_handle).empty()) {
        it->second.alive = false;
        changed.push_back(it->second);
        continue;
      }
      ++spoofed_;
      continue;
    }
    Peer p;
    p.name = name;
    p.role = std::string(tp::to_string_view(s.role));
    p.run_id = run_id;
    p.detail = std::string(tp::to_string_view(s.detail));
    p.robot_id = s.robot_id;
    p.state = s.state;
    p.step = s.step;
    p.alive = info.instance_alive;  // the last sample carries the instance's end when no later one exists
    peers_[{run_id, name}] = p;
    changed.push_back(p);
  }
  return changed;
}

std::optional<Peer> PeerDirectory::find(const std::string& name, const std::string& run_id) const {
  const auto it = peers_.find({run_id, name});
  if (it == peers_.end()) return std::nullopt;
  return it->second;
}

std::vector<Peer> PeerDirectory::ready(const std::string& role, std::uint32_t robot_id,
                                       const std::string& run_id) const {
  std::vector<Peer> out;
  for (const auto& [key, p] : peers_) {
    if (p.ready() && p.role == role && p.robot_id == robot_id && (run_id.empty() || p.run_id == run_id))
      out.push_back(p);
  }
  return out;
}

bool PeerDirectory::wait(const std::function<bool()>& done, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    update();
    if (done()) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    waitset_.wait(std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(100)));
  }
}

std::vector<std::string> PeerDirectory::not_ready(const std::vector<std::string>& names,
                                                  const std::string& run_id) const {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    const auto it = peers_.find({run_id, n});
    if (it == peers_.end() || !it->second.ready()) out.push_back(n);
  }
  return out;
}

const char* state_name(msg::NodeState s) {
  switch (s) {
    case ntvarm_msg_NODE_STARTING:
      return "starting";
    case ntvarm_msg_NODE_READY:
      return "ready";
    case ntvarm_msg_NODE_RUNNING:
      return "running";
    case ntvarm_msg_NODE_FINISHED:
      return "finished";
    case ntvarm_msg_NODE_FAILED:
      return "failed";
  }
  return "?";
}

std::string describe(const Peer& p) {
  return "'" + p.name + "' (" + p.role + ", robot " + std::to_string(p.robot_id) + ", run " +
         (p.run_id.empty() ? std::string("none") : p.run_id) + ", " +
         (p.alive ? state_name(p.state) : "gone") + ")";
}

}  // namespace ntvarm::node
