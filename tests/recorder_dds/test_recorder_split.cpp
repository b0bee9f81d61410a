// `recorder record --split-duration`: a stream recorded from the bus into files of at most D seconds of log
// time each; every message is in exactly one file and every file is a complete recording on its own.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/transport.hpp"
#include "recorder_harness.hpp"

namespace ntvarm {
namespace {

namespace tp = transport;
using Clock = std::chrono::steady_clock;

TEST(RecorderSplit, SplitDurationStartsANewFileEveryDurationOfLogTime) {
  const std::uint32_t domain = tp::test_domain_id();
  const tp::Participant participant(domain, tp::loopback_config());
  const std::string dir = testing::scratch_dir("split_duration");
  constexpr double kSplit = 0.5;  // s
  auto recorder =
      testing::start_recorder({"record", "--domain", std::to_string(domain), "--output", dir + "/split.mcap",
                               "--split-duration", "0.5", "--topics", "ntvarm/joint_state"},
                              dir);
  ASSERT_TRUE(testing::wait_for_log(dir + "/recorder.log", "recording domain", std::chrono::seconds(20)));

  // 420 states at 200 Hz: 2.1 s, so at least 5 windows of 0.5 s.
  constexpr std::uint64_t kCount = 420;
  const tp::Topic<msg::JointState> topic(participant);
  const tp::Writer<msg::JointState> writer(participant, topic, tp::QosProfile::keep_all());
  // By name: once this writer matched the recorder's reader it keeps every sample for it (even one written
  // before the reader matched the writer on its side).
  node::WriterNames names(participant);
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while (!node::unreached_nodes(writer, names, {"recorder"}).empty()) {
    ASSERT_LT(Clock::now(), give_up) << "the recorder's reader did not match";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  tp::Sample<msg::JointState> s;
  tp::assign_joints(s->q, Eigen::Vector2d(0.1, 0.2), "q");
  auto next = Clock::now();
  for (std::uint64_t k = 0; k < kCount; ++k) {
    s->step = k;
    writer.write(s);
    next += std::chrono::milliseconds(5);
    std::this_thread::sleep_until(next);
  }
  ASSERT_TRUE(writer.wait_for_acknowledgments(std::chrono::seconds(10)));
  recorder->kill(SIGINT);
  ASSERT_EQ(recorder->wait_for(std::chrono::seconds(30)), 0) << testing::read_file(dir + "/recorder.log");

  std::vector<std::string> files;
  for (int i = 1;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/split_%03d.mcap", i);
    if (!std::filesystem::exists(dir + name)) break;
    files.push_back(dir + name);
  }
  const std::string out = testing::read_file(dir + "/recorder.out");
  for (const std::string& f : files) EXPECT_NE(out.find("\"" + f + "\""), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/split.mcap")) << "no unsplit file";
  ASSERT_GE(files.size(), 4u) << out;  // 2.1 s of traffic in 0.5 s files

  const auto split_ns = static_cast<mcap::Timestamp>(kSplit * 1e9);
  std::vector<int> seen(kCount, 0);
  std::uint32_t expected_sequence = 0;
  std::vector<mcap::Timestamp> firsts;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    // On its own: indexed, intact, with its schema and channel, and `recorder info` reads it cleanly.
    mcap::Reader r = mcap::Reader::open(f);
    EXPECT_TRUE(r.indexed());
    EXPECT_TRUE(r.issues().empty());
    ASSERT_EQ(r.channels().size(), 1u);
    const mcap::Channel& ch = r.channels().begin()->second;
    EXPECT_EQ(ch.topic, "ntvarm/joint_state");
    ASSERT_EQ(r.schemas().count(ch.schema_id), 1u);
    EXPECT_EQ(r.schemas().at(ch.schema_id).name, "ntvarm::msg::JointState");
    EXPECT_EQ(ch.metadata.at("history"), "keep_all");
    std::string info;
    EXPECT_EQ(testing::run_recorder({"info", f}, dir, "info", &info), 0) << info;

    std::vector<mcap::Timestamp> log_times;
    r.for_each_message({}, mcap::ReadOrder::kFile, [&](const mcap::MessageView& m) {
      const auto state = tp::deserialize<msg::JointState>(
          {reinterpret_cast<const std::byte*>(m.data.data()), m.data.size()});
      ASSERT_LT(state->step, kCount);
      ++seen[state->step];
      EXPECT_EQ(m.header.sequence, expected_sequence++) << "the channel's sequence runs on across files";
      log_times.push_back(m.header.log_time);
    });
    ASSERT_FALSE(log_times.empty()) << "an empty file";
    EXPECT_EQ(r.statistics().message_count, log_times.size());
    // The rotation rule: a message goes to a new file when it is logged >= D after the file's first message.
    EXPECT_LT(log_times.back() - log_times.front(), split_ns);
    if (!firsts.empty()) {
      EXPECT_GE(log_times.front() - firsts.back(), split_ns);
    }
    firsts.push_back(log_times.front());
  }
  for (std::uint64_t k = 0; k < kCount; ++k)
    ASSERT_EQ(seen[k], 1) << "state " << k << " in " << seen[k] << " files";
}

// --duration past what the clock's nanoseconds hold (1e10 s is 1e19 ns, beyond 2^63) records until stopped;
// converted unchecked, the deadline lay in the past and the recorder returned at once.
TEST(RecorderDuration, AHugeDurationRecordsUntilStopped) {
  const std::uint32_t domain = tp::test_domain_id();
  const std::string dir = testing::scratch_dir("huge_duration");
  auto recorder = testing::start_recorder(
      {"record", "--domain", std::to_string(domain), "--output", dir + "/long.mcap", "--duration", "1e10"},
      dir);
  ASSERT_TRUE(testing::wait_for_log(dir + "/recorder.log", "recording domain", std::chrono::seconds(20)));
  EXPECT_TRUE(recorder->running()) << testing::read_file(dir + "/recorder.log");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_TRUE(recorder->running()) << testing::read_file(dir + "/recorder.log");
  recorder->kill(SIGINT);
  EXPECT_EQ(recorder->wait_for(std::chrono::seconds(30)), 0) << testing::read_file(dir + "/recorder.log");
}

}  // namespace
}  // namespace ntvarm
