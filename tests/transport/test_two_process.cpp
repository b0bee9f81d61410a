// Two processes on a private loopback domain: this one plays the plant (JointState(k)), an exec'd peer plays
// the controller (JointCommand(k), tau = 2 q). Discovery, delivery, content and step pairing across
// processes.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <thread>

#include "../support/matched_endpoints.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

using std::chrono::milliseconds;

// Waits up to `timeout` for the child; kills it if it is still running. Returns its exit code, or -1.
int reap(pid_t pid, milliseconds timeout) {
  int status = 0;
  const bool exited = testing::eventually([&] { return waitpid(pid, &status, WNOHANG) == pid; }, timeout);
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts transport_echo_peer (answers `count` states, then exits); -1 if fork failed.
pid_t start_echo_peer(const std::string& domain, const std::string& state_topic,
                      const std::string& command_topic, const std::string& count) {
  const pid_t pid = fork();
  if (pid == 0) {
    // Only exec in the child: the parent's DDS threads do not exist here.
    execl(NTVARM_TRANSPORT_ECHO_PEER, NTVARM_TRANSPORT_ECHO_PEER, domain.c_str(), state_topic.c_str(),
          command_topic.c_str(), count.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

TEST(TwoProcess, LockstepRoundTrip) {
  constexpr int kSteps = 50;
  const std::string domain = std::to_string(test_domain_id());
  const std::string state_topic = testing::unique_topic("two_process_state");
  const std::string command_topic = testing::unique_topic("two_process_command");
  const std::string count = std::to_string(kSteps);

  Participant participant = testing::make_participant();
  Topic<msg::JointState> states(participant, state_topic);
  Topic<msg::JointCommand> commands(participant, command_topic);
  Writer<msg::JointState> state_writer(participant, states, QosProfile::keep_all());
  Reader<msg::JointCommand> command_reader(participant, commands, QosProfile::keep_all());
  WaitSet waitset(participant);
  waitset.attach(command_reader, 0);

  const pid_t pid = start_echo_peer(domain, state_topic, command_topic, count);
  ASSERT_GE(pid, 0);

  const bool discovered =
      ntvarm::testing::wait_for_matched_readers(state_writer, 1, std::chrono::seconds(4)) &&
      ntvarm::testing::wait_for_matched_writers(command_reader, 1, std::chrono::seconds(4));
  if (!discovered) {
    reap(pid, milliseconds(0));
    FAIL() << "the peer process was not discovered within 4 s";
  }

  std::vector<double> round_trip_us;
  Sample<msg::JointState> state;
  state->robot_id = 1;
  for (int k = 0; k < kSteps; ++k) {
    state->step = static_cast<std::uint64_t>(k);
    const Eigen::VectorXd q = testing::pattern(7, 0.01 * k);
    assign_joints(state->q, q, "q");
    const auto sent = std::chrono::steady_clock::now();
    state_writer.write(state);
    const auto answer = testing::take_valid(command_reader, waitset, 1, std::chrono::seconds(2));
    round_trip_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - sent).count());
    ASSERT_EQ(answer.size(), 1u) << "no answer to step " << k;
    const msg::JointCommand& c = *answer[0].data;
    EXPECT_EQ(c.step, static_cast<std::uint64_t>(k));
    EXPECT_EQ(c.sequence_number, static_cast<std::uint64_t>(k));
    EXPECT_EQ(to_string_view(c.source), "transport_echo_peer");
    // 2 q is exact in binary floating point.
    EXPECT_EQ(joints_to_vector(c.tau, "tau", 7), 2.0 * q);
  }
  EXPECT_EQ(reap(pid, milliseconds(4000)), 0);

  // The first exchange also waits for the peer to learn of this writer (a reliable heartbeat period).
  const double first = round_trip_us.front();
  std::sort(round_trip_us.begin() + 1, round_trip_us.end());
  std::printf("two-process round trip: first %.0f us; next %d: median %.0f us, max %.0f us\n", first,
              kSteps - 1, round_trip_us[1 + (kSteps - 1) / 2], round_trip_us.back());
}

// An observer (recorder, estimator) takes a high participant index so that writers serve the loop's readers
// first. Started before the others, as the launcher starts the recorder, it must still be discovered at once
// by a participant that comes later: at the top index (23) that took 7.6 s (Cyclone's periodic
// announcement), at the one below it 5 ms.
TEST(TwoProcess, ObserverStartedFirstIsDiscoveredAtOnce) {
  const auto id = static_cast<std::uint32_t>(test_domain_id());
  const std::string domain = std::to_string(id);
  const std::string state_topic = testing::unique_topic("observer_state");
  const std::string command_topic = testing::unique_topic("observer_command");
  Participant observer = node_participant(id, true, {}, as_observer({}));
  Topic<msg::JointState> states(observer, state_topic);
  Writer<msg::JointState> writer(observer, states, QosProfile::keep_all());
  // Past the observer's first announcements (a peer starting during them learns of it from those).
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const pid_t pid = start_echo_peer(domain, state_topic, command_topic, "1");
  ASSERT_GE(pid, 0);
  const auto start = std::chrono::steady_clock::now();
  const bool discovered = ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(3));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reap(pid, milliseconds(0));
  EXPECT_TRUE(discovered) << "the peer started after the observer was not discovered within 3 s";
  std::printf("observer discovered by a later peer after %.3f s\n", seconds);
}

// A reader that stops acknowledging (its process stopped) fills a reliable keep-all writer's history; the
// writer then blocks for its max_blocking_time and fails. try_write returns false and counts it, where
// write throws, so that a node can go on without that reader.
TEST(TwoProcess, TryWriteCountsWhatAStoppedReaderHoldsUp) {
  const std::string domain = std::to_string(test_domain_id());
  const std::string state_topic = testing::unique_topic("stopped_reader_state");
  const std::string command_topic = testing::unique_topic("stopped_reader_command");
  Participant participant = testing::make_participant();
  Topic<msg::JointState> states(participant, state_topic);
  Writer<msg::JointState> writer(participant, states, QosProfile::keep_all());
  const pid_t pid = start_echo_peer(domain, state_topic, command_topic, "1000000");
  ASSERT_GE(pid, 0);
  if (!ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(4))) {
    reap(pid, milliseconds(0));
    FAIL() << "the peer process was not discovered within 4 s";
  }
  kill(pid, SIGSTOP);
  Sample<msg::JointState> state;
  assign_joints(state->q, testing::pattern(7, 0.1), "q");
  // Cyclone blocks a writer once its unacknowledged samples pass WhcHigh (500 kB by default): a few
  // thousand of these.
  std::uint64_t accepted = 0;
  bool refused = false;
  for (int k = 0; k < 200000 && !refused; ++k) {
    state->step = static_cast<std::uint64_t>(k);
    if (writer.try_write(state)) {
      ++accepted;
    } else {
      refused = true;
    }
  }
  kill(pid, SIGKILL);
  reap(pid, milliseconds(2000));
  EXPECT_TRUE(refused) << "200000 samples were accepted with the reader stopped";
  EXPECT_EQ(writer.failed(), 1u);
  EXPECT_EQ(writer.written(), accepted);
  EXPECT_EQ(writer.last_failure(), "Timeout");
}

// A live reader that is starved of CPU (here: its process stopped) while a never-blocking loop writer goes
// on must still get every sample once it runs again, as a recorder on a loaded machine must: the datagrams
// it could not take are dropped by its socket and re-sent on its request from the writer's history, which
// on node_participant's loopback domain holds kLoopbackNeverBlockingDepth samples (64 lost hundreds here)
// and never makes the writer wait.
TEST(TwoProcess, AStoppedReaderThatResumesGetsEverySampleOfTheNeverBlockingWriter) {
  constexpr int kSamples = 1500;  // well past a default socket buffer of small datagrams, within the depth
  static_assert(kSamples < kLoopbackNeverBlockingDepth);
  const std::uint32_t domain_id = static_cast<std::uint32_t>(test_domain_id());
  const std::string state_topic = testing::unique_topic("starved_reader_state");
  const std::string command_topic = testing::unique_topic("starved_reader_command");
  Participant participant = node_participant(domain_id, true);
  Topic<msg::JointState> states(participant, state_topic);
  Topic<msg::JointCommand> commands(participant, command_topic);
  Writer<msg::JointState> writer(participant, states, participant.never_blocking());
  Reader<msg::JointCommand> command_reader(participant, commands, QosProfile::keep_all());
  const pid_t pid =
      start_echo_peer(std::to_string(domain_id), state_topic, command_topic, std::to_string(kSamples));
  ASSERT_GE(pid, 0);
  if (!ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(4)) ||
      !ntvarm::testing::wait_for_matched_writers(command_reader, 1, std::chrono::seconds(4))) {
    reap(pid, milliseconds(0));
    FAIL() << "the peer process was not discovered within 4 s";
  }
  kill(pid, SIGSTOP);
  Sample<msg::JointState> state;
  assign_joints(state->q, testing::pattern(7, 0.1), "q");
  double longest_write_s = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    state->step = static_cast<std::uint64_t>(k);
    const auto start = std::chrono::steady_clock::now();
    EXPECT_TRUE(writer.try_write(state)) << "write " << k << " gave up on the stopped reader";
    longest_write_s = std::max(
        longest_write_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::this_thread::sleep_for(milliseconds(300));
  kill(pid, SIGCONT);
  std::set<std::uint64_t> answered;
  testing::eventually(
      [&] {
        for (auto& r : command_reader.take(4096)) answered.insert(r.data->step);
        return answered.size() == static_cast<std::size_t>(kSamples);
      },
      milliseconds(10000));
  EXPECT_EQ(reap(pid, milliseconds(4000)), 0);
  EXPECT_EQ(writer.failed(), 0u);
  // Not one write waited out the max_blocking_time (100 ms) of a writer that Cyclone holds back.
  EXPECT_LT(longest_write_s, 0.1);
  EXPECT_EQ(answered.size(), static_cast<std::size_t>(kSamples))
      << "the resumed reader answered " << answered.size() << " of " << kSamples << " states";
}

}  // namespace
}  // namespace ntvarm::transport
