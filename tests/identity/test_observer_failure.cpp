// A node whose named observers never come fails, and says so first: each of the four loop nodes (plant,
// controller, estimator, wire) publishes a FAILED NodeStatus naming the missing observer before it stops,
// so the launcher, which reads the statuses, learns why. The observer here never exists; the wait is 1 s.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "../controller_node/child_process.hpp"
#include "ntvarm/controller/controller_node.hpp"
#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/estimator/estimator_node.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm {
namespace {

namespace tp = transport;
using namespace std::chrono_literals;

constexpr const char* kAbsent = "absent_recorder";
constexpr const char* kWhy = "no match with the named observers 'absent_recorder'";

std::string temp_prefix(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ntvarm_observer_failure_" + std::to_string(getpid()) + "_" + name))
      .string();
}

// A node run in-process in a forked child (its start_timeout, 1 s here, is no flag of its executable). A
// process holds one DDS domain of an id: the child is forked before this process makes any.
class ForkedNode {
 public:
  explicit ForkedNode(const std::function<void()>& run) {
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      int code = 0;
      try {
        run();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        code = 2;
      }
      std::fflush(stderr);
      _exit(code);
    }
  }
  ForkedNode(const ForkedNode&) = delete;
  ForkedNode& operator=(const ForkedNode&) = delete;
  ~ForkedNode() {
    if (!exit_code_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool running() {
    int status = 0;
    if (!exit_code_ && waitpid(pid_, &status, WNOHANG) == pid_)
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return !exit_code_;
  }
  std::optional<int> exit_code() const { return exit_code_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

template <class Options>
Options in_process_options(const std::string& name, int domain_id) {
  Options o;
  o.node_name = name;
  o.participant.node_name = name;
  o.domain_id = static_cast<std::uint32_t>(domain_id);
  o.loopback = true;
  o.model = load_robot("thesis2link");
  o.observers = {kAbsent};
  o.start_timeout = 1.0;
  return o;
}

tp::ParticipantSettings named(const std::string& name) {
  tp::ParticipantSettings s;
  s.node_name = name;
  return s;
}

TEST(ObserverWaitFailure, EveryLoopNodeAnnouncesFailedNamingTheMissingObserver) {
  const int domain_id = tp::test_domain_id();
  ForkedNode controller([&] {
    auto o = in_process_options<controller::NodeOptions>("ctrl", domain_id);
    o.config = controller::parse_node_config("controllers: [{type: pd_gravity}]", "test");
    o.config.host.active = o.config.host.controllers.front().name;
    controller::run_controller_node(o);
  });
  ForkedNode estimator(
      [&] { estimator::run_estimator_node(in_process_options<estimator::NodeOptions>("est", domain_id)); });
  // Its peer never comes either: after 1 s it starts anyway (safe hold), then waits for the observer.
  test::ChildProcess plant(
      {NTVARM_PLANT_NODE_BIN, "--name", "plant", "--peers", "ghost", "--state-readers", "ghost",
       "--command-writers", "ghost", "--start-timeout", "1", "--observers", kAbsent, "--log-level", "warn"},
      domain_id, temp_prefix("plant"));
  test::ChildProcess wire({NTVARM_WIRE_NODE_BIN, "--name", "wire", "--start-timeout", "1", "--observers",
                           kAbsent, "--log-level", "warn"},
                          domain_id, temp_prefix("wire"));

  // The FAILED status is latched: this reader gets it even if it matched the writer after it was written.
  tp::Domain domain(static_cast<std::uint32_t>(domain_id), tp::loopback_config());
  tp::Participant watcher(domain, named("watcher"));
  tp::Topic<msg::NodeStatus> topic(watcher);
  tp::Reader<msg::NodeStatus> statuses(watcher, topic, tp::QosProfile::latched(8).across_runs());
  std::map<std::string, std::string> failed;  // node -> the detail of its FAILED status
  const auto take = [&] {
    statuses.take_each([&](const msg::NodeStatus& s, const tp::SampleInfo& info) {
      if (info.valid_data && s.state == ntvarm_msg_NODE_FAILED)
        failed[std::string(tp::to_string_view(s.node))] = std::string(tp::to_string_view(s.detail));
    });
  };
  const auto give_up = std::chrono::steady_clock::now() + 60s;
  while ((controller.running() || estimator.running() || plant.running() || wire.running()) &&
         std::chrono::steady_clock::now() < give_up) {
    take();
    std::this_thread::sleep_for(10ms);
  }
  take();

  EXPECT_EQ(controller.exit_code(), std::optional<int>(2));
  EXPECT_EQ(estimator.exit_code(), std::optional<int>(2));
  EXPECT_NE(plant.wait_for(0ms), std::optional<int>(0)) << plant.err();
  EXPECT_NE(wire.wait_for(0ms), std::optional<int>(0)) << wire.err();
  for (const std::string node : {"ctrl", "est", "plant", "wire"}) {
    const auto it = failed.find(node);
    if (it == failed.end()) {
      ADD_FAILURE() << node << " stopped without a FAILED status";
      continue;
    }
    EXPECT_NE(it->second.find(kWhy), std::string::npos) << node << ": " << it->second;
  }
}

}  // namespace
}  // namespace ntvarm
