// The node processes of a benchmark run, started through the launcher library's ChildProcess: each one's
// merged output goes line by line to DIR/logs/<name>.log (its last JSON line, the node's summary, is kept),
// and the NodeStatus topic says when a node is ready, running and finished. A benchmark that drives several
// node sets the launcher does not know (several robots in one domain, nodes under real-time scheduling)
// builds on this instead of the launcher's run loop.
#pragma once

#include <poll.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::bench {

class NodeProcesses {
 public:
  struct Node {
    std::string name;
    launch::ChildProcess process;
    std::ofstream log;
    std::size_t lines = 0;
    std::string last_json;  // the last output line that starts with '{' (the nodes print their summary so)
    std::optional<launch::ExitStatus> exit;
  };

  explicit NodeProcesses(const std::string& dir) : log_dir_(dir + "/logs") {
    std::filesystem::create_directories(log_dir_);
  }

  /// Starts a node. `cpus` (empty: the CPUs this process may use) is the affinity it starts with, which a
  /// node without a --cpu option of its own keeps; `nice` the levels it starts below this process.
  Node& start(const std::string& name, const std::string& program, const std::vector<std::string>& args,
              const std::vector<int>& cpus = {}, int nice = 0) {
    auto node = std::make_unique<Node>(
        Node{name, launch::ChildProcess(program, args, {}, cpus, nice), {}, 0, {}, {}});
    node->log.open(log_dir_ + "/" + name + ".log");
    nodes_.push_back(std::move(node));
    return *nodes_.back();
  }

  /// Waits up to `timeout` for output, writes what came to the logs and reaps nodes that ended.
  void pump(std::chrono::milliseconds timeout) {
    std::vector<pollfd> fds;
    std::vector<Node*> owners;
    for (auto& n : nodes_) {
      if (n->process.output_fd() >= 0) {
        fds.push_back(pollfd{n->process.output_fd(), POLLIN, 0});
        owners.push_back(n.get());
      }
    }
    if (fds.empty()) {
      std::this_thread::sleep_for(timeout);
    } else {
      ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
    }
    for (auto& n : nodes_) {
      read(*n);
      if (!n->exit) {
        n->exit = n->process.poll_exit();
        if (n->exit) read(*n);  // what it wrote last
      }
    }
  }

  /// Pumps until `done` or the timeout; returns whether `done` became true.
  bool pump_until(const std::function<bool()>& done, std::chrono::duration<double> timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
      if (std::chrono::steady_clock::now() > until) return false;
      pump(std::chrono::milliseconds(10));
    }
    return true;
  }

  /// SIGINT to every node still running, SIGKILL after `grace`.
  void stop_all(std::chrono::duration<double> grace) {
    for (auto& n : nodes_) {
      if (!n->exit) n->process.send(SIGINT);
    }
    pump_until([&] { return all_ended(); }, grace);
    for (auto& n : nodes_) {
      if (!n->exit) n->process.send(SIGKILL);
    }
    pump_until([&] { return all_ended(); }, std::chrono::seconds(5));
  }

  bool all_ended() const {
    for (const auto& n : nodes_) {
      if (!n->exit) return false;
    }
    return true;
  }

  std::vector<std::unique_ptr<Node>>& nodes() { return nodes_; }
  Node& node(const std::string& name) {
    for (auto& n : nodes_) {
      if (n->name == name) return *n;
    }
    throw std::logic_error("no node " + name);
  }

 private:
  void read(Node& n) {
    for (const std::string& line : n.process.read_lines()) {
      ++n.lines;
      n.log << line << '\n';
      if (!line.empty() && line.front() == '{') n.last_json = line;
    }
    n.log.flush();
  }

  std::string log_dir_;
  std::vector<std::unique_ptr<Node>> nodes_;
};

/// What the nodes of a domain say about themselves (NodeStatus, latched), with the time each state of each
/// node was first seen here.
class NodeStatusWatch {
 public:
  explicit NodeStatusWatch(std::uint32_t domain)
      : participant_(transport::node_participant(domain, true)),
        topic_(participant_),
        reader_(participant_, topic_, transport::QosProfile::latched(8)) {}

  void take() {
    const auto now = std::chrono::steady_clock::now();
    while (reader_.take_each([&](const msg::NodeStatus& s, const transport::SampleInfo&) {
      seen_.try_emplace({std::string(s.node), static_cast<int>(s.state)}, now);
    }) > 0) {
    }
  }

  /// When `node` was first seen in `state` (READY, RUNNING, FINISHED, ...), if it was.
  std::optional<std::chrono::steady_clock::time_point> when(const std::string& node,
                                                            msg::NodeState state) const {
    const auto it = seen_.find({node, static_cast<int>(state)});
    if (it == seen_.end()) return std::nullopt;
    return it->second;
  }
  bool has(const std::string& node, msg::NodeState state) const { return when(node, state).has_value(); }
  /// READY or anything after it.
  bool ready(const std::string& node) const {
    return has(node, ntvarm_msg_NODE_READY) || has(node, ntvarm_msg_NODE_RUNNING) ||
           has(node, ntvarm_msg_NODE_FINISHED);
  }

 private:
  transport::Participant participant_;
  transport::Topic<msg::NodeStatus> topic_;
  transport::Reader<msg::NodeStatus> reader_;
  std::map<std::pair<std::string, int>, std::chrono::steady_clock::time_point> seen_;
};

}  // namespace ntvarm::bench
