// `recorder play` options end to end: the player is the real CLI in a child process, this process subscribes
// (reliable keep-all, so every sample published reaches it, in order) on a private domain.
//   --loop: passes > 1, the file's samples repeated in order
//   --start-offset: the first sample played is the first one logged at/after file start + offset
//   --paused + SIGHUP steps: exactly one sample per step, SIGUSR2 resumes with the rest
//   --topics REGEX (whole topic name) and --remap FROM=TO
//   --realtime-priority / --spin-us: the same samples, in order; a priority out of range is an error
#include <gtest/gtest.h>

#include <csignal>
#include <regex>

#include "../support/matched_endpoints.hpp"
#include "ntvarm/transport/transport.hpp"
#include "recorder_harness.hpp"
#include "synthetic_recording.hpp"

namespace ntvarm {
namespace {

namespace tp = transport;
using Clock = std::chrono::steady_clock;

std::uint64_t json_count(const std::string& out, const std::string& key) {
  std::smatch m;
  return std::regex_search(out, m, std::regex("\"" + key + "\":\\s*([0-9]+)")) ? std::stoull(m[1].str()) : 0;
}

// A subscriber on one topic of type T, collecting what it receives.
template <class T>
class Subscriber {
 public:
  Subscriber(const tp::Participant& p, const std::string& topic,
             const tp::QosProfile& qos = tp::QosProfile::keep_all())
      : topic_(p, topic), reader_(p, topic_, qos) {}

  // Takes what arrived; returns how many samples have been received in all.
  std::size_t poll() {
    reader_.take_each([&](const T& s, const tp::SampleInfo&) { received.push_back(s.step); });
    return received.size();
  }
  // Polls until `count` samples were received in all; false on timeout.
  bool wait_for(std::size_t count, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (poll() < count) {
      if (Clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }
  bool wait_for_writer(std::chrono::seconds timeout) {
    return ntvarm::testing::wait_for_matched_writers(reader_, 1, timeout);
  }

  std::vector<std::uint64_t> received;  // the step field of each sample, in arrival order

 private:
  tp::Topic<T> topic_;
  tp::Reader<T> reader_;
};

// The subscribers' participant announces the node name "subscriber": the player waits for its readers by
// that name (--wait-for) on every channel it plays.
tp::ParticipantSettings subscriber_settings() {
  tp::ParticipantSettings settings;
  settings.node_name = "subscriber";
  return settings;
}

struct PlayTest : ::testing::Test {
  PlayTest()
      : domain(tp::test_domain_id()),
        participant(tp::Domain(domain, tp::loopback_config()), subscriber_settings()),
        dir(testing::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name())) {}
  std::vector<std::string> play_args(std::vector<std::string> extra) const {
    std::vector<std::string> args{"play",       dir + "/in.mcap", "--domain", std::to_string(domain),
                                  "--wait-for", "subscriber"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  std::uint32_t domain;
  tp::Participant participant;
  std::string dir;
};

TEST_F(PlayTest, LoopRepeatsTheFileInOrder) {
  testing::write_file(dir + "/in.mcap", mcap::Compression::kZstd, std::string(msg::idl_text()), 50);
  Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
  auto player = testing::start_recorder(
      play_args({"--loop", "--rate", "0", "--topics", "ntvarm/joint_state"}), dir, "play");
  ASSERT_TRUE(states.wait_for(3 * 50, std::chrono::seconds(30))) << testing::read_file(dir + "/play.log");
  player->kill(SIGINT);
  ASSERT_EQ(player->wait_for(std::chrono::seconds(30)), 0) << testing::read_file(dir + "/play.log");
  const std::string out = testing::read_file(dir + "/play.out");
  const std::uint64_t published = json_count(out, "published"), passes = json_count(out, "passes");
  // 150 samples received means three passes were complete before the stop.
  EXPECT_GE(passes, 3u) << out;
  EXPECT_GE(published, passes * 50) << out;
  EXPECT_LT(published, (passes + 1) * 50) << "a stopped pass is not counted" << out;
  // The player waited for every acknowledgment before exiting: all of it is here.
  states.poll();
  ASSERT_EQ(states.received.size(), published);
  for (std::size_t i = 0; i < states.received.size(); ++i) {
    ASSERT_EQ(states.received[i], i % 50) << "sample " << i;
  }
}

TEST_F(PlayTest, StartOffsetBeginsAtTheFirstMessageLoggedAtOrAfterIt) {
  testing::write_file(dir + "/in.mcap");  // states 1 ms apart: state k logged at file start + k ms
  // 0.05 s: state 50 is logged exactly at the offset (inclusive); 0.0505 s: state 51 is the first after it.
  for (const auto& [offset, first] :
       std::vector<std::pair<std::string, std::uint64_t>>{{"0.05", 50}, {"0.0505", 51}}) {
    SCOPED_TRACE("--start-offset " + offset);
    Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
    std::string out;
    ASSERT_EQ(testing::run_recorder(
                  play_args({"--start-offset", offset, "--rate", "0", "--topics", "ntvarm/joint_state"}), dir,
                  "play", &out),
              0)
        << testing::read_file(dir + "/play.log");
    states.wait_for(200 - first, std::chrono::seconds(5));
    ASSERT_EQ(states.received.size(), 200 - first) << out;
    for (std::size_t i = 0; i < states.received.size(); ++i) ASSERT_EQ(states.received[i], first + i);
    EXPECT_EQ(json_count(out, "published"), 200 - first);
  }
}

// Past the last message: 1e10 s is 1e19 ns, below 2^64; 1e11 s is 1e20 ns, which wrapped to a small offset
// and played every message (issue 19). Both publish nothing.
TEST_F(PlayTest, StartOffsetPastTheEndPublishesNothing) {
  testing::write_file(dir + "/in.mcap");
  for (const std::string offset : {"1e10", "1e11", "1e300"}) {
    SCOPED_TRACE("--start-offset " + offset);
    Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
    std::string out;
    ASSERT_EQ(testing::run_recorder(
                  play_args({"--start-offset", offset, "--rate", "0", "--topics", "ntvarm/joint_state"}), dir,
                  "play", &out),
              0)
        << testing::read_file(dir + "/play.log");
    // A sample published before the player exited arrives within milliseconds on loopback.
    EXPECT_FALSE(states.wait_for(1, std::chrono::milliseconds(500))) << states.received.size() << " received";
    EXPECT_EQ(json_count(out, "published"), 0u) << out;
  }
}

TEST_F(PlayTest, StepsWhilePausedPublishOneMessageEachAndResumePlaysTheRest) {
  testing::write_file(dir + "/in.mcap");
  Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
  auto player = testing::start_recorder(
      play_args({"--paused", "--rate", "1", "--topics", "ntvarm/joint_state"}), dir, "play");
  // Matched writer: the player's participant exists, so its signal handlers (installed first) are in place.
  ASSERT_TRUE(states.wait_for_writer(std::chrono::seconds(20)));
  constexpr std::size_t kSteps = 5;
  for (std::size_t i = 0; i < kSteps; ++i) {
    // One signal at a time: a second SIGHUP sent before the first is handled would merge with it.
    player->kill(SIGHUP);
    ASSERT_TRUE(states.wait_for(i + 1, std::chrono::seconds(10))) << "step " << i;
    ASSERT_EQ(states.received.size(), i + 1) << "a step published more than one message";
    EXPECT_EQ(states.received[i], i);
  }
  // Still paused: nothing more comes (the player publishes within milliseconds when it is not held).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(states.poll(), kSteps);
  player->kill(SIGUSR2);
  ASSERT_TRUE(states.wait_for(200, std::chrono::seconds(20))) << states.received.size();
  ASSERT_EQ(player->wait_for(std::chrono::seconds(20)), 0) << testing::read_file(dir + "/play.log");
  for (std::size_t i = 0; i < states.received.size(); ++i) ASSERT_EQ(states.received[i], i);
  EXPECT_EQ(states.poll(), 200u);
  EXPECT_EQ(json_count(testing::read_file(dir + "/play.out"), "published"), 200u);
}

TEST_F(PlayTest, TopicsRegexPlaysOnlyTheWholeNamesItMatches) {
  testing::write_file(dir + "/in.mcap");  // 200 states, 3 node statuses, 5 commands
  Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
  Subscriber<msg::JointCommand> commands(participant, "ntvarm/joint_command");
  Subscriber<msg::NodeStatus> statuses(participant, "ntvarm/node_status", tp::QosProfile::latched(8));
  std::string out;
  ASSERT_EQ(testing::run_recorder(play_args({"--rate", "0", "--topics", "ntvarm/joint_(state|command)"}), dir,
                                  "play", &out),
            0)
      << testing::read_file(dir + "/play.log");
  EXPECT_TRUE(states.wait_for(200, std::chrono::seconds(5)));
  EXPECT_TRUE(commands.wait_for(5, std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(states.poll(), 200u);
  EXPECT_EQ(commands.poll(), 5u);
  EXPECT_EQ(statuses.poll(), 0u) << "node_status does not match the regex";
  EXPECT_EQ(json_count(out, "published"), 205u) << out;

  // The regex must match the whole name: "joint_state" alone matches no topic.
  ASSERT_EQ(
      testing::run_recorder(play_args({"--rate", "0", "--topics", "joint_state"}), dir, "play_part", &out),
      0);
  EXPECT_EQ(json_count(out, "published"), 0u) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex("\"published\":\\s*0\\b"))) << out;
  // A regex that does not parse: a clear error.
  EXPECT_EQ(testing::run_recorder(play_args({"--topics", "ntvarm/(joint"}), dir, "play_bad"), 2);
  EXPECT_NE(testing::read_file(dir + "/play_bad.log").find("--topics: invalid regular expression"),
            std::string::npos);
}

TEST_F(PlayTest, RemapPublishesATopicUnderTheNewName) {
  testing::write_file(dir + "/in.mcap");
  Subscriber<msg::JointState> original(participant, "ntvarm/joint_state");
  Subscriber<msg::JointState> renamed(participant, "replay/joint_state");
  std::string out;
  ASSERT_EQ(testing::run_recorder(play_args({"--rate", "0", "--topics", "ntvarm/joint_state", "--remap",
                                             "ntvarm/joint_state=replay/joint_state"}),
                                  dir, "play", &out),
            0)
      << testing::read_file(dir + "/play.log");
  ASSERT_TRUE(renamed.wait_for(200, std::chrono::seconds(5))) << out;
  for (std::size_t i = 0; i < renamed.received.size(); ++i) ASSERT_EQ(renamed.received[i], i);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(original.poll(), 0u) << "the recorded name is not published any more";
  EXPECT_EQ(renamed.poll(), 200u);
  // A rule without '=': a clear error naming it.
  EXPECT_EQ(testing::run_recorder(play_args({"--remap", "ntvarm/joint_state"}), dir, "play_bad"), 2);
  EXPECT_NE(testing::read_file(dir + "/play_bad.log").find("topic remap 'ntvarm/joint_state'"),
            std::string::npos)
      << testing::read_file(dir + "/play_bad.log");
}

TEST_F(PlayTest, RealtimePriorityAndSpinPlayEverySampleInOrder) {
  testing::write_file(dir + "/in.mcap");
  std::string out;
  EXPECT_EQ(testing::run_recorder(play_args({"--realtime-priority", "100"}), dir, "play_range"), 2);
  EXPECT_NE(testing::read_file(dir + "/play_range.log").find("--realtime-priority must be in 1..99"),
            std::string::npos)
      << testing::read_file(dir + "/play_range.log");
  EXPECT_NE(testing::run_recorder(play_args({"--spin-us", "-5"}), dir, "play_spin"), 0);

  Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
  const int rc = testing::run_recorder(play_args({"--rate", "1", "--realtime-priority", "10", "--spin-us",
                                                  "200", "--topics", "ntvarm/joint_state"}),
                                       dir, "play", &out);
  const std::string log = testing::read_file(dir + "/play.log");
  if (rc == 2 && log.find("SCHED_FIFO refused") != std::string::npos) {
    GTEST_SKIP() << "SCHED_FIFO is not permitted here: " << log;
  }
  ASSERT_EQ(rc, 0) << log;
  ASSERT_TRUE(states.wait_for(200, std::chrono::seconds(5))) << out;
  for (std::size_t i = 0; i < states.received.size(); ++i) ASSERT_EQ(states.received[i], i);
}

// --wait-for waits by name on each played channel: a subscriber that reads the states only does not let
// the commands go out to nobody (a wait satisfied by one channel's match would), and a named node that is not
// there fails the player, naming what is missing, instead of a count any reader satisfies.
TEST_F(PlayTest, WaitForNeedsTheNamedReaderOnEveryPlayedChannel) {
  testing::write_file(dir + "/in.mcap");  // 200 states, 3 node statuses, 5 commands
  Subscriber<msg::JointState> states(participant, "ntvarm/joint_state");
  const std::vector<std::string> both = {
      "--rate", "0", "--topics", "ntvarm/joint_(state|command)", "--wait-for-timeout", "2"};
  std::vector<std::string> args = play_args(both);
  EXPECT_EQ(testing::run_recorder(args, dir, "play_states_only"), 2);
  const std::string log = testing::read_file(dir + "/play_states_only.log");
  EXPECT_NE(log.find("no reader of 'subscriber' on 'ntvarm/joint_command'"), std::string::npos) << log;
  EXPECT_EQ(log.find("on 'ntvarm/joint_state'"), std::string::npos) << "the states' reader matched: " << log;
  EXPECT_EQ(states.poll(), 0u) << "nothing is played before every named reader matched";

  // Restricted to the channels it reads (NAME@REGEX), it plays everything, the states all received.
  args.insert(args.end(), {"--wait-for", "nobody@ntvarm/none"});
  EXPECT_EQ(testing::run_recorder(args, dir, "play_no_channel"), 2);
  EXPECT_NE(testing::read_file(dir + "/play_no_channel.log").find("no played channel is selected"),
            std::string::npos);
  std::string out;
  std::vector<std::string> restricted{"play",       dir + "/in.mcap",
                                      "--domain",   std::to_string(domain),
                                      "--wait-for", "subscriber@ntvarm/joint_state"};
  restricted.insert(restricted.end(), both.begin(), both.end());
  ASSERT_EQ(testing::run_recorder(restricted, dir, "play", &out), 0) << testing::read_file(dir + "/play.log");
  EXPECT_TRUE(states.wait_for(200, std::chrono::seconds(5))) << states.received.size();
  for (std::size_t i = 0; i < states.received.size(); ++i) ASSERT_EQ(states.received[i], i);
  EXPECT_EQ(json_count(out, "published"), 205u) << out;

  // A node that is not there: the player fails at the timeout, naming it.
  std::vector<std::string> absent{"play",       dir + "/in.mcap", "--domain", std::to_string(domain),
                                  "--wait-for", "nobody"};
  absent.insert(absent.end(), both.begin(), both.end());
  EXPECT_EQ(testing::run_recorder(absent, dir, "play_absent"), 2);
  EXPECT_NE(testing::read_file(dir + "/play_absent.log").find("no reader of 'nobody' on 'ntvarm/joint_"),
            std::string::npos)
      << testing::read_file(dir + "/play_absent.log");
}

}  // namespace
}  // namespace ntvarm
