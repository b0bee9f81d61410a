// Named observers (node::Observer): a node's writers wait, by the name the observer's participant announces,
// for its readers before the node says READY, so an observer that must get what the node writes whole (the
// run's recorder) gets it from the first, even when it starts late and reads volatile, with no history kept
// for it. And the recorder's reader that a node's writer matches is the one that records that writer.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../controller_node/child_process.hpp"
#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/node/observers.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::node {
namespace {

namespace tp = transport;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ntvarm_observers_" + std::to_string(getpid()) + "_" + name))
      .string();
}

tp::ParticipantSettings named(const std::string& name) {
  tp::ParticipantSettings s;
  s.node_name = name;
  return s;
}

template <class Fn>
bool eventually(Fn&& done, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(ReadyWaitsForNamedObservers, ParsesNameAndTopicPattern) {
  const Observer all = parse_observer("recorder");
  EXPECT_EQ(all.node, "recorder");
  EXPECT_TRUE(all.reads("ntvarm/controller_status"));
  const Observer some = parse_observer("recorder@ntvarm/(plant|controller)_status");
  EXPECT_EQ(some.node, "recorder");
  EXPECT_TRUE(some.reads("ntvarm/plant_status"));
  EXPECT_FALSE(some.reads("ntvarm/plant_status_x"));  // the pattern matches the whole topic
  EXPECT_FALSE(some.reads("ntvarm/joint_state"));
  EXPECT_THROW(parse_observer("@ntvarm/.*"), std::invalid_argument);
  EXPECT_THROW(parse_observer("recorder@("), std::invalid_argument);
}

// Another node's readers on every topic do not stand for the observer; the observer's reader on the topics
// it reads does, and a topic it does not read is not waited for. On timeout the error names the observer
// and the topic, and is announced (the node's FAILED status) before it is thrown; a wait that goes on
// announces nothing.
TEST(ReadyWaitsForNamedObservers, WaitsForTheObserverByNameOnTheTopicsItReads) {
  tp::Domain domain(tp::test_domain_id(), tp::loopback_config());
  tp::Participant node(domain, named("node"));
  tp::Topic<msg::ControllerStatus> status_topic(node, "obs_test/status");
  tp::Topic<msg::ControllerStatus> other_topic(node, "obs_test/other");
  tp::Writer<msg::ControllerStatus> status(node, status_topic, tp::QosProfile::latched());
  tp::Writer<msg::ControllerStatus> other(node, other_topic, tp::QosProfile::latched());
  const std::vector<const tp::WriterBase*> writers{&status, &other};
  const std::vector<Observer> observers{parse_observer("obs@obs_test/status")};
  std::vector<std::string> announced;  // the node's FAILED announcements, each with the error it throws
  const FailureAnnouncement failed{[&](const std::string& why) { announced.push_back(why); }, status};

  tp::Participant stranger(domain, named("stranger"));
  tp::Topic<msg::ControllerStatus> s1(stranger, "obs_test/status"), s2(stranger, "obs_test/other");
  tp::Reader<msg::ControllerStatus> r1(stranger, s1, tp::QosProfile::reliable()),
      r2(stranger, s2, tp::QosProfile::reliable());
  ASSERT_TRUE(eventually([&] { return status.matched_readers() >= 1 && other.matched_readers() >= 1; }, 10s));
  try {
    wait_for_observers(
        node, writers, observers, "node", {300ms, true}, [] { return false; }, failed);
    FAIL() << "a stranger's readers stood for the observer";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'obs' (reader of 'obs_test/status')"), std::string::npos) << what;
    EXPECT_EQ(what.find("obs_test/other"), std::string::npos) << what;
    ASSERT_EQ(announced.size(), 1u);
    EXPECT_EQ(announced.front(), what);
  }

  // A restarted node's wait is not required: it goes on, after a shorter wait.
  EXPECT_NO_THROW(wait_for_observers(
      node, writers, observers, "node", observer_wait(30.0, true), [] { return false; }, failed));
  EXPECT_EQ(observer_wait(30.0, true).timeout, 2s);
  EXPECT_EQ(observer_wait(30.0, false).timeout, 30s);
  EXPECT_EQ(announced.size(), 1u) << "a restarted node's wait that goes on announced a failure";

  tp::Participant obs(domain, named("obs"));
  tp::Topic<msg::ControllerStatus> o1(obs, "obs_test/status");
  tp::Reader<msg::ControllerStatus> reader(obs, o1, tp::QosProfile::reliable());
  const auto started = Clock::now();
  EXPECT_NO_THROW(wait_for_observers(
      node, writers, observers, "node", {10s, true}, [] { return false; }, failed));
  EXPECT_LT(Clock::now() - started, 10s);
  EXPECT_EQ(announced.size(), 1u) << "a wait that succeeded announced a failure";
}

// The controller's READY waits for the observer its configuration names. The observer here starts seconds
// after the controller and reads with volatile keep-last-1 readers, which get nothing written before they
// matched (the controller's status history does not reach them): it still gets the READY NodeStatus and the
// status of step 0, because the controller wrote them only once its writers had matched these readers.
TEST(ReadyWaitsForNamedObservers, LateVolatileObserverGetsTheControllersReadyStatus) {
  const int domain_id = tp::test_domain_id(1);
  const std::string config = temp_path("controller.yaml");
  // It reads the statuses only: the controller's commands and shadows are not waited for.
  std::ofstream(config) << "controllers: [{type: pd_gravity}]\n"
                           "observers: ['late_rec@ntvarm/(controller|node)_status']\n";
  test::ChildProcess controller(
      {NTVARM_CONTROLLER_NODE_BIN, "--name", "ctrl", "--config", config, "--log-level", "info"}, domain_id,
      temp_path("controller"));
  tp::Domain domain(static_cast<std::uint32_t>(domain_id), tp::loopback_config());
  tp::Participant watcher(domain, named("watcher"));
  PeerDirectory directory(watcher);
  ASSERT_TRUE(directory.wait([&] { return directory.find("ctrl", "").has_value(); }, 30s))
      << controller.err();
  directory.wait([] { return false; }, 1500ms);
  ASSERT_TRUE(directory.find("ctrl", "").has_value());
  EXPECT_EQ(directory.find("ctrl", "")->state, ntvarm_msg_NODE_STARTING)
      << "READY before the named observer was there";

  tp::Participant late(domain, named("late_rec"));
  tp::Topic<msg::ControllerStatus> status_topic(late);
  tp::Topic<msg::NodeStatus> node_topic(late);
  tp::Reader<msg::ControllerStatus> statuses(late, status_topic, tp::QosProfile::reliable(1));
  tp::Reader<msg::NodeStatus> nodes(late, node_topic, tp::QosProfile::reliable(1).across_runs());
  std::optional<std::uint64_t> first_status_step;
  bool ready_seen = false;
  const bool got = eventually(
      [&] {
        statuses.take_each([&](const msg::ControllerStatus& s, const tp::SampleInfo& info) {
          if (info.valid_data && !first_status_step) first_status_step = s.step;
        });
        nodes.take_each([&](const msg::NodeStatus& s, const tp::SampleInfo& info) {
          if (info.valid_data && tp::to_string_view(s.node) == "ctrl" && s.state == ntvarm_msg_NODE_READY)
            ready_seen = true;
        });
        return first_status_step.has_value() && ready_seen;
      },
      20s);
  EXPECT_TRUE(got) << controller.err();
  EXPECT_TRUE(ready_seen);
  EXPECT_EQ(first_status_step, std::optional<std::uint64_t>(0));
  EXPECT_TRUE(controller.running()) << controller.err();
  std::remove(config.c_str());
}

// The recorder has, from its start, one reader per known topic in the class the nodes write it with, so a
// node's latched status writer that waited for the recorder by name matched the reader that records it. Each
// status is written once the one before was acknowledged (delivered to every reader the writer matched),
// with a history of one: all are recorded. Were the matched reader of another class (volatile), the
// recording one would be made only once the recorder had discovered the writer, after the wait, and get the
// last status alone. A count of readers is asserted on this private domain only, where the recorder is the
// one peer.
TEST(ReadyWaitsForNamedObservers, RecorderRecordsEveryStatusOfAWriterThatWaitedForIt) {
  const int domain_id = tp::test_domain_id(2);
  const std::string output = temp_path("statuses.mcap");
  test::ChildProcess recorder({NTVARM_RECORDER_BIN, "record", "--name", "recorder", "--output", output},
                              domain_id, temp_path("recorder"));
  tp::Domain domain(static_cast<std::uint32_t>(domain_id), tp::loopback_config());
  tp::Participant node(domain, named("ctrl"));
  tp::Topic<msg::ControllerStatus> status_topic(node);
  tp::Topic<msg::NodeStatus> node_topic(node);
  tp::Writer<msg::ControllerStatus> status(node, status_topic, tp::QosProfile::latched());
  NodeStatusWriter node_status(node, node_topic, "ctrl", "controller");
  wait_for_observers(node, {&status, &node_status.writer()}, {parse_observer("recorder")}, "ctrl",
                     {30s, true}, [] { return false; }, {[](const std::string&) {}, node_status.writer()});
  constexpr std::uint64_t kStatuses = 5;
  tp::Sample<msg::ControllerStatus> s;
  tp::assign_string(s->active, "pd", "active");
  tp::assign_string(s->previous, "", "previous");
  tp::assign_string(s->last_event, "", "last_event");
  for (std::uint64_t k = 0; k < kStatuses; ++k) {
    s->step = k;
    status.write(s);
    status.wait_for_acknowledgments(5s);
  }
  std::uint64_t failures = 0;
  for (const auto state : {ntvarm_msg_NODE_READY, ntvarm_msg_NODE_RUNNING, ntvarm_msg_NODE_FINISHED}) {
    node_status.publish(state, 0, "", failures);
    node_status.writer().wait_for_acknowledgments(5s);
  }
  // One reader of the recorder matches each writer, the one that records it: a second, of another class,
  // could have been the one the wait stood for. (The recorder makes a missing class's reader on discovering
  // the writer, within milliseconds; 500 ms leaves it the time.)
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(status.matched_readers(), 1);
  EXPECT_EQ(node_status.writer().matched_readers(), 1);
  recorder.terminate();
  ASSERT_EQ(recorder.wait_for(20s), std::optional<int>(0)) << recorder.err();
  // The summary is the last line of its output.
  std::string out = recorder.out();
  while (!out.empty() && out.back() == '\n') out.pop_back();
  const auto summary = nlohmann::json::parse(out.substr(out.rfind('\n') + 1));
  EXPECT_EQ(summary["topics"].value("ntvarm/controller_status", 0u), kStatuses) << out;
  EXPECT_EQ(summary["topics"].value("ntvarm/node_status", 0u), 3u) << out;
  EXPECT_EQ(failures, 0u);
  std::remove(output.c_str());
}

}  // namespace
}  // namespace ntvarm::node
