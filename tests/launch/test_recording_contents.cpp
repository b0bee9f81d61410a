// recording_contents judges a recording by the step and sequence numbers its samples carry. A synthetic
// recording, written with our MCAP writer from serialized samples, has a known gap, repeat and second source.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ntvarm/launch/recording_contents.hpp"
#include "ntvarm/mcap/writer.hpp"
#include "ntvarm/transport/bounded_string.hpp"
#include "ntvarm/transport/cdr.hpp"

namespace {

namespace fs = std::filesystem;
using ntvarm::launch::recording_contents;

template <class T>
void write_sample(ntvarm::mcap::Writer& w, std::uint16_t channel, std::uint32_t seq, const T& sample) {
  const auto cdr = ntvarm::transport::serialize(sample);
  w.write(channel, seq, seq, seq, {reinterpret_cast<const std::uint8_t*>(cdr.data()), cdr.size()});
}

ntvarm::msg::JointCommand command(std::uint64_t sequence, const char* source) {
  ntvarm::msg::JointCommand c{};
  c.sequence_number = sequence;
  c.step = sequence;
  ntvarm::transport::assign_string(c.source, source, "source");
  return c;
}

TEST(RecordingContents, CountsGapsAndRepeatsPerStream) {
  const fs::path path = fs::temp_directory_path() / ("contents_" + std::to_string(getpid()) + ".mcap");
  {
    ntvarm::mcap::Writer w(path.string());
    const std::uint8_t idl[] = {'x'};
    const auto s_state = w.add_schema("ntvarm::msg::JointState", "omgidl", idl);
    const auto s_command = w.add_schema("ntvarm::msg::JointCommand", "omgidl", idl);
    const auto states = w.add_channel("ntvarm/joint_state", s_state, "cdr");
    const auto commands = w.add_channel("ntvarm/joint_command", s_command, "cdr");
    std::uint32_t seq = 0;
    // Steps 0..9 of robot 0 without step 4 and with step 7 twice; robot 1 steps 0..2.
    for (std::uint64_t k : {0, 1, 2, 3, 5, 6, 7, 7, 8, 9}) {
      ntvarm::msg::JointState s{};
      s.step = k;
      write_sample(w, states, seq++, s);
    }
    for (std::uint64_t k : {0, 1, 2}) {
      ntvarm::msg::JointState s{};
      s.robot_id = 1;
      s.step = k;
      write_sample(w, states, seq++, s);
    }
    // Source "controller" 0..4 complete; source "rogue" 10 and 13.
    for (std::uint64_t n : {0, 1, 2, 3, 4}) write_sample(w, commands, seq++, command(n, "controller"));
    for (std::uint64_t n : {10, 13}) write_sample(w, commands, seq++, command(n, "rogue"));
    const std::uint8_t junk[] = {0, 1, 0, 0, 9};  // a CDR header and too few bytes for a JointState
    w.write(states, seq, seq, seq, junk);
    w.close();
  }
  const auto r = recording_contents(path.string());
  fs::remove(path);
  const auto& robot0 = r["states"]["ntvarm/joint_state"]["0"];
  EXPECT_EQ(robot0["samples"], 10);
  EXPECT_EQ(robot0["first_step"], 0);
  EXPECT_EQ(robot0["last_step"], 9);
  EXPECT_EQ(robot0["missing"], 1);
  EXPECT_EQ(robot0["repeated"], 1);
  const auto& robot1 = r["states"]["ntvarm/joint_state"]["1"];
  EXPECT_EQ(robot1["samples"], 3);
  EXPECT_EQ(robot1["missing"], 0);
  EXPECT_EQ(robot1["repeated"], 0);
  const auto& controller = r["commands"]["ntvarm/joint_command"]["0"]["controller"];
  EXPECT_EQ(controller["samples"], 5);
  EXPECT_EQ(controller["missing"], 0);
  EXPECT_EQ(controller["last_sequence"], 4);
  const auto& rogue = r["commands"]["ntvarm/joint_command"]["0"]["rogue"];
  EXPECT_EQ(rogue["missing"], 2);
  EXPECT_EQ(r["undecodable"]["ntvarm/joint_state"], 1);
}

TEST(RecordingContents, RefusesAFileThatIsNotMcap) {
  const fs::path path = fs::temp_directory_path() / ("not_mcap_" + std::to_string(getpid()));
  { std::ofstream(path) << "hello"; }
  EXPECT_THROW(recording_contents(path.string()), std::runtime_error);
  fs::remove(path);
}

}  // namespace
