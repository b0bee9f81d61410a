// The nodes on the domain as their NodeStatus announces them (name, role, robot, run, state), so a tool or a
// node that needs a peer waits for that peer by identity, never for a count of matched endpoints (which any
// observer, a recorder say, satisfies). A status is accepted only from a participant that announces the same
// node name, so one participant cannot speak for another. Peers are kept by (run id, name), as NodeStatus is
// keyed: two runs on one domain use the same node names, and one must never stand for the other.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::node {

struct Peer {
  std::string name, role, run_id, detail;
  std::uint32_t robot_id = 0;
  msg::NodeState state = ntvarm_msg_NODE_STARTING;
  std::uint64_t step = 0;
  bool alive = true;  // false: its status has no writer any more (it ended or was lost)
  bool ready() const { return alive && (state == ntvarm_msg_NODE_READY || state == ntvarm_msg_NODE_RUNNING); }
};

class PeerDirectory {
 public:
  /// Reads NodeStatus on `participant` (across runs); `check_names`: refuse statuses whose writer's
  /// participant announces another node name (counted in spoofed()).
  explicit PeerDirectory(const transport::Participant& participant, bool check_names = true);

  /// Takes what arrived; returns the peers that changed.
  std::vector<Peer> update();
  /// By (run id, node name).
  const std::map<std::pair<std::string, std::string>, Peer>& peers() const { return peers_; }
  /// The node of this name in run `run_id` ("": the nodes of no run).
  std::optional<Peer> find(const std::string& name, const std::string& run_id) const;
  /// Ready peers with this role and robot (and run, unless run_id is empty).
  std::vector<Peer> ready(const std::string& role, std::uint32_t robot_id,
                          const std::string& run_id = {}) const;

  /// Waits until `done()` holds after an update, or the timeout ends; returns done().
  bool wait(const std::function<bool()>& done, std::chrono::nanoseconds timeout);
  /// Of `names`, those not ready in `run_id` (empty when all are).
  std::vector<std::string> not_ready(const std::vector<std::string>& names, const std::string& run_id) const;

  std::uint64_t spoofed() const { return spoofed_; }
  transport::Reader<msg::NodeStatus>& reader() { return reader_; }

 private:
  transport::Topic<msg::NodeStatus> topic_;
  transport::Reader<msg::NodeStatus> reader_;
  transport::WaitSet waitset_;
  std::optional<WriterNames> names_;
  std::map<std::pair<std::string, std::string>, Peer> peers_;  // by (run id, name)
  std::uint64_t spoofed_ = 0;
};

/// A node's own latched NodeStatus writer (across runs).
transport::QosProfile node_status_qos();

/// "name (role, robot N, run R, STATE)" for messages.
std::string describe(const Peer& p);
const char* state_name(msg::NodeState s);

}  // namespace ntvarm::node
