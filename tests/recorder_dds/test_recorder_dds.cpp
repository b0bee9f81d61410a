// The recorder end to end over DDS: plant_node and ntvarm_pd_peer in lockstep, recorded by `recorder record`
// in another process, on a private domain; then play --lockstep, export, info, and recovery after kill -9.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/transport/transport.hpp"
#include "recorder_harness.hpp"

namespace ntvarm {
namespace {

namespace tp = transport;
using testing::ChildProcess;

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

TEST(RecorderDds, LockstepRunIsRecordedWithoutAGap) {
  const tp::Participant participant(tp::test_domain_id(), tp::loopback_config());
  const auto t0 = std::chrono::steady_clock::now();
  const testing::LockstepRun run = testing::record_lockstep_run(participant, "full", "10");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("lockstep run of 10 s simulated (10001 steps) recorded in %.2f s wall\n", wall);
  ASSERT_EQ(run.plant_rc, 0) << "see " << run.dir;
  ASSERT_EQ(run.recorder_rc, 0) << "see " << run.dir;

  // Every state of steps 0..10000, each once, in order: the plant publishes them on a reliable keep-all
  // writer.
  const auto states = testing::read_topic(run.recording, "ntvarm/joint_state");
  ASSERT_EQ(states.size(), 10001u);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const auto s = tp::deserialize<msg::JointState>(states[k].cdr);
    ASSERT_EQ(s->step, k) << "gap or duplicate at record " << k;
    ASSERT_EQ(states[k].header.sequence, k);
  }
  // Every command the peer sent (one per state, step k answering state k, its own counter without a gap).
  const auto commands = testing::read_topic(run.recording, "ntvarm/joint_command");
  EXPECT_EQ(commands.size(), testing::peer_answered(run.peer_out));
  ASSERT_EQ(commands.size(), 10001u);
  for (std::size_t k = 0; k < commands.size(); ++k) {
    const auto c = tp::deserialize<msg::JointCommand>(commands[k].cdr);
    ASSERT_EQ(c->step, k);
    ASSERT_EQ(c->sequence_number, k);
    ASSERT_EQ(commands[k].header.sequence, k);
  }

  // Channel layout: omgidl schema named after the type holding the whole IDL, cdr, the writer's QoS.
  mcap::Reader reader = mcap::Reader::open(run.recording);
  EXPECT_TRUE(reader.indexed());
  EXPECT_TRUE(reader.issues().empty());
  bool saw_state_channel = false;
  for (const auto& [id, ch] : reader.channels()) {
    const mcap::Schema& schema = reader.schemas().at(ch.schema_id);
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(std::string(schema.data.begin(), schema.data.end()), std::string(msg::idl_text()));
    if (ch.topic == "ntvarm/joint_state") {
      saw_state_channel = true;
      EXPECT_EQ(schema.name, "ntvarm::msg::JointState");
      EXPECT_EQ(ch.metadata.at("reliability"), "reliable");
      // The plant's state writer is never-blocking (reliable keep-last, as deep as the loopback domain
      // allows): a dead reader cannot stall it, a starved live one may fall that far behind.
      EXPECT_EQ(ch.metadata.at("history"), "keep_last");
      EXPECT_EQ(ch.metadata.at("depth"), std::to_string(tp::kLoopbackNeverBlockingDepth));
      EXPECT_EQ(ch.metadata.at("durability"), "volatile");
    }
    if (ch.topic == "ntvarm/node_status") {
      EXPECT_EQ(ch.metadata.at("durability"), "transient_local");
    }
  }
  EXPECT_TRUE(saw_state_channel);
  // Publish time is the plant's source timestamp, log time the (later) receive time.
  EXPECT_GT(states.front().header.publish_time, 0u);
  EXPECT_GE(states.front().header.log_time, states.front().header.publish_time);
  for (const auto& c : reader.chunk_indexes()) EXPECT_EQ(c.compression, "zstd");
}

TEST(RecorderDds, LockstepReplayReproducesTheRecordedCommandsBitForBit) {
  const tp::Participant participant(tp::test_domain_id(), tp::loopback_config());
  const testing::LockstepRun run = testing::record_lockstep_run(participant, "replay", "2");
  ASSERT_EQ(run.plant_rc, 0) << "see " << run.dir;
  ASSERT_EQ(run.recorder_rc, 0);
  const auto recorded = testing::read_topic(run.recording, "ntvarm/joint_command");
  ASSERT_EQ(recorded.size(), 2001u);

  // A fresh controller with the same law, fed the recorded states one step at a time.
  ChildProcess peer("bin/ntvarm_pd_peer",
                    {"--domain", run.domain, "--setpoint", "0.7,0.4", "--idle-exit", "2"},
                    run.dir + "/replay_peer.out");
  const std::string out = run.dir + "/replayed.mcap";
  std::string summary;
  const int rc =
      testing::run_recorder({"play", run.recording, "--domain", run.domain, "--lockstep", "--output", out},
                            run.dir, "replay", &summary);
  ASSERT_EQ(rc, 0) << summary << testing::read_file(run.dir + "/replay.log");
  const auto replayed = testing::read_topic(out, "ntvarm/joint_command");
  ASSERT_EQ(replayed.size(), testing::read_topic(run.recording, "ntvarm/joint_state").size());
  // The recording's last state ended the plant's run; the peer may or may not have answered it before the
  // recorder stopped, so compare what both have.
  ASSERT_LE(recorded.size(), replayed.size());
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    ASSERT_EQ(recorded[k].cdr, replayed[k].cdr) << "command " << k << " differs";
  }
  // The output also holds the states as sent, equal to the recorded ones.
  const auto sent = testing::read_topic(out, "ntvarm/joint_state");
  const auto states = testing::read_topic(run.recording, "ntvarm/joint_state");
  ASSERT_EQ(sent.size(), states.size());
  for (std::size_t k = 0; k < sent.size(); ++k) ASSERT_EQ(sent[k].cdr, states[k].cdr);
}

// Splits a CSV file into rows of cells (the export writes no quoted cells for these numeric topics).
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(RecorderDds, ExportAndInfoShowWhatWasPublished) {
  // What the bus carried, seen by an independent subscriber in this process .
  const std::uint32_t domain = tp::test_domain_id();
  tp::Participant participant(domain, tp::loopback_config());
  tp::Topic<msg::JointState> state_topic(participant);
  tp::Topic<msg::JointCommand> command_topic(participant);
  tp::Reader<msg::JointState> states(participant, state_topic, tp::QosProfile::keep_all());
  tp::Reader<msg::JointCommand> commands(participant, command_topic, tp::QosProfile::keep_all());
  const testing::LockstepRun run = testing::record_lockstep_run(participant, "export", "1");
  ASSERT_EQ(run.plant_rc, 0) << "see " << run.dir;
  std::map<std::uint64_t, tp::Sample<msg::JointState>> seen_states;
  std::map<std::uint64_t, tp::Sample<msg::JointCommand>> seen_commands;
  for (auto& r : states.take(100000)) seen_states.insert_or_assign(r.data->step, std::move(r.data));
  for (auto& r : commands.take(100000)) seen_commands.insert_or_assign(r.data->step, std::move(r.data));
  ASSERT_EQ(seen_states.size(), 1001u);

  const std::string csv_dir = run.dir + "/csv";
  std::string out;
  ASSERT_EQ(testing::run_recorder({"export", run.recording, "--csv", csv_dir}, run.dir, "export", &out), 0)
      << out;
  const auto rows = read_csv(csv_dir + "/ntvarm_joint_state.csv");
  ASSERT_EQ(rows.size(), 1002u);  // header + 1001 states
  const std::vector<std::string> header = rows[0];
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t step = column("step"), q1 = column("q1"), q2 = column("q2"), qd2 = column("qd2"),
                    qt1 = column("q_true1"), sim_time = column("sim_time");
  for (const std::size_t k : {0u, 1u, 437u, 1000u}) {
    const std::vector<std::string>& row = rows[k + 1];
    const msg::JointState& s = seen_states.at(k).get();
    EXPECT_EQ(std::stoull(row[step]), s.step);
    // %.17g reads back to the same double: compare the bits.
    EXPECT_EQ(bits(std::strtod(row[q1].c_str(), nullptr)), bits(s.q._buffer[0]));
    EXPECT_EQ(bits(std::strtod(row[q2].c_str(), nullptr)), bits(s.q._buffer[1]));
    EXPECT_EQ(bits(std::strtod(row[qd2].c_str(), nullptr)), bits(s.qd._buffer[1]));
    EXPECT_EQ(bits(std::strtod(row[qt1].c_str(), nullptr)), bits(s.q_true._buffer[0]));
    EXPECT_EQ(bits(std::strtod(row[sim_time].c_str(), nullptr)), bits(s.sim_time));
  }
  const auto cmd_rows = read_csv(csv_dir + "/ntvarm_joint_command.csv");
  ASSERT_GE(cmd_rows.size(), 1001u);
  const std::vector<std::string>& ch = cmd_rows[0];
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(ch.begin(), ch.end(), n) - ch.begin());
  };
  ASSERT_LT(col("tau2"), ch.size());
  ASSERT_LT(col("source"), ch.size());
  for (const std::size_t k : {0u, 500u, 999u}) {
    const msg::JointCommand& c = seen_commands.at(k).get();
    EXPECT_EQ(cmd_rows[k + 1][col("source")], std::string(c.source));
    EXPECT_EQ(cmd_rows[k + 1][col("controller")], "pd_gravity");
    EXPECT_EQ(bits(std::strtod(cmd_rows[k + 1][col("tau2")].c_str(), nullptr)), bits(c.tau._buffer[1]));
  }

  ASSERT_EQ(testing::run_recorder({"info", run.recording}, run.dir, "info", &out), 0) << out;
  EXPECT_NE(out.find("ntvarm/joint_state  1001 msgs  [ntvarm::msg::JointState (omgidl), cdr]"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("ntvarm/joint_command  " + std::to_string(cmd_rows.size() - 1) + " msgs"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("zstd"), std::string::npos) << out;
}

// The last "wrote chunk" line of a recorder's log: messages per topic the file held when it was written (the
// line follows the chunk's write(2)); empty if no chunk was written.
std::map<std::string, std::uint64_t> last_chunk_written(const std::string& log) {
  std::map<std::string, std::uint64_t> counts;
  std::stringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("recorder: wrote chunk ") || !line.ends_with(" ns)")) continue;  // whole lines only
    counts.clear();
    std::stringstream words(line);
    for (std::string word; words >> word;) {
      const std::size_t eq = word.find('=');
      if (eq != std::string::npos) counts[word.substr(0, eq)] = std::stoull(word.substr(eq + 1));
    }
  }
  return counts;
}

// What a kill -9 keeps is what the recorder handed to the kernel: the chunks it logged as written. A bound in
// wall time ("everything received more than 1 s before the kill") is not the recorder's to keep: a chunk
// closes 1 s after it opened only once the writer's thread gets the CPU, and the recorder takes samples from
// DDS when it is scheduled, not when this process's reader sees them.
TEST(RecorderDds, RecoverAfterKillNineKeepsEveryChunkTheRecorderReportedWritten) {
  const std::string dir = testing::scratch_dir("kill9");
  const std::string domain = std::to_string(tp::test_domain_id());
  const std::string recording = dir + "/killed.mcap";
  const std::string log = dir + "/recorder.log";
  auto recorder = testing::start_recorder({"record", "--domain", domain, "--output", recording}, dir);
  ASSERT_TRUE(testing::wait_for_log(log, "recording domain", std::chrono::seconds(20)));
  testing::IdentifiedLockstep h =
      testing::start_identified_lockstep(dir, domain, {"--duration", "600"}, {"--setpoint", "0.5,0.5"});
  ChildProcess& plant = *h.plant;
  ChildProcess& peer = *h.peer;
  // Killed with a chunk open: once a written chunk holds enough of the run, the loop runs on and the next
  // one fills.
  const auto states_written = [&] {
    const auto w = last_chunk_written(testing::read_file(log));
    return w.count("ntvarm/joint_state") ? w.at("ntvarm/joint_state") : 0;
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (states_written() <= 100 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::uint64_t kill_time = realtime_ns();
  recorder->kill(SIGKILL);
  recorder->wait_for(std::chrono::seconds(5));
  plant.kill(SIGTERM);
  peer.kill(SIGTERM);
  plant.wait_for(std::chrono::seconds(10));

  // Read after the kill: every line the recorder wrote before it died is in the log.
  const std::map<std::string, std::uint64_t> written = last_chunk_written(testing::read_file(log));
  const std::uint64_t must_states =
      written.count("ntvarm/joint_state") ? written.at("ntvarm/joint_state") : 0;
  const std::uint64_t must_commands =
      written.count("ntvarm/joint_command") ? written.at("ntvarm/joint_command") : 0;
  ASSERT_GT(must_states, 100u) << "the run made too little progress to test anything; see " << dir;
  ASSERT_GT(must_commands, 100u) << "see " << dir;
  const std::string recovered = dir + "/recovered.mcap";
  std::string out;
  ASSERT_EQ(testing::run_recorder({"recover", recording, recovered}, dir, "recover", &out), 0) << out;
  const auto got = testing::read_topic(recovered, "ntvarm/joint_state");
  ASSERT_GE(got.size(), must_states) << out;
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(tp::deserialize<msg::JointState>(got[k].cdr)->step, k) << "gap in the recovered states";
  }
  const auto got_commands = testing::read_topic(recovered, "ntvarm/joint_command");
  ASSERT_GE(got_commands.size(), must_commands);
  for (std::size_t k = 0; k < got_commands.size(); ++k) {
    ASSERT_EQ(tp::deserialize<msg::JointCommand>(got_commands[k].cdr)->step, k)
        << "gap in the recovered commands";
  }
  const std::uint64_t newest = got.empty() ? 0 : got.back().header.log_time;
  std::printf(
      "kill -9: %llu states in the chunks logged as written, %zu recovered, the newest logged %.3f s "
      "before the kill\n",
      static_cast<unsigned long long>(must_states), got.size(), (kill_time - newest) * 1e-9);
  mcap::Reader r = mcap::Reader::open(recovered);
  EXPECT_TRUE(r.indexed());
  EXPECT_TRUE(r.issues().empty());
}

}  // namespace
}  // namespace ntvarm
