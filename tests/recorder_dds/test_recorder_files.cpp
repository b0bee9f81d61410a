// The recorder's file side without the plant: play of a synthetic recording recorded again by `recorder
// record` (bytes, QoS, topic filter), and bad input (truncated file, unknown compression, a schema that does
// not parse).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "ntvarm/mcap/writer.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/transport/transport.hpp"
#include "recorder_harness.hpp"
#include "synthetic_recording.hpp"

namespace ntvarm {
namespace {

namespace tp = transport;
namespace rec = recorder;

// The CDR payload without the encapsulation header and the end padding its options declare (Cyclone pads a
// sample on the wire to a multiple of 4 bytes and says so in the low 2 bits; transport::serialize does not
// pad).
std::vector<std::byte> payload(const std::vector<std::byte>& cdr) {
  if (cdr.size() < 4) return {};
  const std::size_t pad = std::to_integer<std::size_t>(cdr[3]) & 3u;
  return std::vector<std::byte>(cdr.begin() + 4,
                                cdr.end() - static_cast<std::ptrdiff_t>(std::min(pad, cdr.size() - 4)));
}

using testing::SyntheticFile;
using testing::write_file;

TEST(RecorderFiles, QosMetadataRoundTripsAndRejectsNonsense) {
  tp::QosProfile q = tp::QosProfile::latched(4).in_partitions({"a", "b"});
  q.reliability = tp::Reliability::best_effort;
  const tp::QosProfile back = rec::qos_from_metadata(rec::qos_to_metadata(q));
  EXPECT_EQ(back.reliability, q.reliability);
  EXPECT_EQ(back.durability, q.durability);
  EXPECT_EQ(back.history, q.history);
  EXPECT_EQ(back.depth, 4);
  EXPECT_EQ(back.partitions, q.partitions);
  EXPECT_THROW(rec::qos_from_metadata({{"reliability", "sometimes"}}), std::invalid_argument);
  EXPECT_THROW(rec::qos_from_metadata({{"depth", "0"}}), std::invalid_argument);
  EXPECT_THROW(rec::qos_from_metadata({{"depth", "3x"}}), std::invalid_argument);
}

TEST(RecorderFiles, EveryIdlTypeIsKnownAndResolvable) {
  ASSERT_EQ(rec::known_types().size(), msg::type_names().size());
  for (const std::string_view name : msg::type_names()) {
    const rec::KnownType* t = rec::find_type(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_EQ(std::string_view(t->descriptor->m_typename), name);
    mcap::Schema schema{1, std::string(name), "omgidl", rec::schema_data()};
    mcap::Channel channel{0, 1, "x", "cdr", {}};
    std::string error;
    EXPECT_EQ(rec::resolve_channel(channel, &schema, error), t) << error;
  }
  EXPECT_EQ(rec::find_type("ntvarm::msg::Nope"), nullptr);
}

TEST(RecorderFiles, PlayedFileIsRecordedAgainByteForByteWithItsQos) {
  const std::string dir = testing::scratch_dir("play_record");
  const SyntheticFile f = write_file(dir + "/in.mcap");
  const std::string domain = std::to_string(tp::test_domain_id());
  // Discovery only (no default-topic readers): the recorder's readers follow the player's writers' QoS.
  auto recorder =
      testing::start_recorder({"record", "--domain", domain, "--output", dir + "/again.mcap", "--compression",
                               "lz4", "--no-default-topics", "--topics", "ntvarm/(joint_state|node_status)"},
                              dir);
  ASSERT_TRUE(testing::wait_for_log(dir + "/recorder.log", "recording domain", std::chrono::seconds(20)));
  // The player waits for the recorder's readers (by its name) on the two channels it records; the recorder
  // creates them once it discovers the player's writers. The commands are played too, for its filter.
  std::string out;
  const int rc = testing::run_recorder({"play", dir + "/in.mcap", "--domain", domain, "--rate", "0",
                                        "--wait-for", "recorder@ntvarm/(joint_state|node_status)"},
                                       dir, "play", &out);
  EXPECT_EQ(rc, 0) << out << testing::read_file(dir + "/play.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  recorder->kill(SIGTERM);
  ASSERT_EQ(recorder->wait_for(std::chrono::seconds(20)), 0) << testing::read_file(dir + "/recorder.log");

  const auto states = testing::read_topic(dir + "/again.mcap", "ntvarm/joint_state");
  ASSERT_EQ(states.size(), f.states.size()) << testing::read_file(dir + "/recorder.log");
  for (std::size_t k = 0; k < states.size(); ++k)
    ASSERT_EQ(payload(states[k].cdr), payload(f.states[k])) << k;
  const auto statuses = testing::read_topic(dir + "/again.mcap", "ntvarm/node_status");
  ASSERT_EQ(statuses.size(), f.statuses.size());
  for (std::size_t k = 0; k < statuses.size(); ++k) {
    ASSERT_EQ(payload(statuses[k].cdr), payload(f.statuses[k])) << k;
  }
  EXPECT_TRUE(testing::read_topic(dir + "/again.mcap", "ntvarm/joint_command").empty()) << "filtered out";

  mcap::Reader r = mcap::Reader::open(dir + "/again.mcap");
  for (const auto& [id, ch] : r.channels()) {
    if (ch.topic == "ntvarm/node_status") {
      EXPECT_EQ(ch.metadata.at("durability"), "transient_local");
    } else {
      EXPECT_EQ(ch.metadata.at("history"), "keep_all");
      EXPECT_EQ(ch.metadata.at("durability"), "volatile");
    }
  }
  for (const auto& c : r.chunk_indexes()) EXPECT_EQ(c.compression, "lz4");
}

TEST(RecorderFiles, PlayAtRecordedRateTakesTheRecordedTime) {
  // 200 states 1 ms apart: 0.199 s at rate 1, 0.0995 s at rate 2. The pacer releases no message before its
  // due time and the wall time counts from before the first, so the run never takes less; its start-up
  // (participant, writers) and the machine's scheduling (2 loaded cores) may add up to 80 ms. (The pacer's
  // arithmetic itself is checked on an injected clock, test_replay_pacer.)
  const std::string dir = testing::scratch_dir("play_rate");
  write_file(dir + "/in.mcap");
  const std::string domain = std::to_string(tp::test_domain_id());
  for (const double rate : {1.0, 2.0}) {
    std::string out;
    ASSERT_EQ(testing::run_recorder({"play", dir + "/in.mcap", "--domain", domain, "--rate",
                                     std::to_string(rate), "--topics", "ntvarm/joint_state"},
                                    dir, "rate", &out),
              0)
        << out;
    std::smatch wall_match;
    ASSERT_TRUE(std::regex_search(out, wall_match, std::regex("\"wall_time_s\":\\s*([-0-9.eE+]+)"))) << out;
    const double wall = std::stod(wall_match[1].str());
    EXPECT_GE(wall, 0.199 / rate) << out;
    EXPECT_LT(wall, 0.199 / rate + 0.08) << out;
    EXPECT_TRUE(std::regex_search(out, std::regex("\"published\":\\s*200\\b"))) << out;
  }
}

TEST(RecorderFiles, TruncatedFileStillExportsWhatIsIntact) {
  const std::string dir = testing::scratch_dir("truncated");
  const SyntheticFile f = write_file(dir + "/full.mcap");
  const auto size = std::filesystem::file_size(dir + "/full.mcap");
  std::filesystem::copy_file(dir + "/full.mcap", dir + "/cut.mcap");
  std::filesystem::resize_file(dir + "/cut.mcap", size / 2);
  std::string out;
  EXPECT_EQ(testing::run_recorder({"info", dir + "/cut.mcap"}, dir, "info", &out), 3) << "damage is reported";
  EXPECT_NE(out.find("linear scan"), std::string::npos) << out;
  EXPECT_EQ(testing::run_recorder({"export", dir + "/cut.mcap", "--csv", dir + "/csv"}, dir, "export", &out),
            3);
  std::ifstream csv(dir + "/csv/ntvarm_joint_state.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  // Half the file: some of the 200 states, not none, and never more than were written.
  EXPECT_GT(rows, 20u);
  EXPECT_LT(rows, 201u);
  EXPECT_NE(testing::read_file(dir + "/export.log").find("file @"), std::string::npos);
  // A path that is not there, and a file that is not MCAP: a clear error, exit code 2.
  EXPECT_EQ(testing::run_recorder({"info", dir + "/missing.mcap"}, dir, "missing"), 2);
  std::ofstream(dir + "/text.mcap") << "not an mcap file at all";
  EXPECT_EQ(testing::run_recorder({"export", dir + "/text.mcap", "--csv", dir + "/x"}, dir, "text"), 2);
  EXPECT_NE(testing::read_file(dir + "/text.log").find("error:"), std::string::npos);
}

TEST(RecorderFiles, UnknownCompressionIsReportedAndTheRestRead) {
  const std::string dir = testing::scratch_dir("compression");
  write_file(dir + "/in.mcap", mcap::Compression::kLz4);
  // Rename the compression of every chunk record from "lz4" to "xyz": same length, so the file stays framed.
  std::ifstream in(dir + "/in.mcap", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::size_t renamed = 0;
  for (std::size_t at = bytes.find("lz4"); at != std::string::npos && renamed < 2;
       at = bytes.find("lz4", at + 3)) {
    bytes.replace(at, 3, "xyz");
    ++renamed;
  }
  ASSERT_EQ(renamed, 2u);
  std::ofstream(dir + "/odd.mcap", std::ios::binary) << bytes;
  std::string out;
  EXPECT_EQ(testing::run_recorder({"export", dir + "/odd.mcap", "--csv", dir + "/csv"}, dir, "export", &out),
            3);
  const std::string log = testing::read_file(dir + "/export.log");
  EXPECT_NE(log.find("xyz"), std::string::npos) << log;
  std::ifstream csv(dir + "/csv/ntvarm_joint_state.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GT(rows, 100u) << "the chunks with a known compression are exported";
  EXPECT_LT(rows, 201u);
}

TEST(RecorderFiles, ChannelWithASchemaThatDoesNotParseIsSkippedTheOthersKept) {
  const std::string dir = testing::scratch_dir("bad_schema");
  write_file(dir + "/in.mcap", mcap::Compression::kZstd, "module ntvarm { this is not IDL");
  std::string out;
  EXPECT_EQ(testing::run_recorder({"export", dir + "/in.mcap", "--csv", dir + "/csv"}, dir, "export", &out),
            3);
  const std::string log = testing::read_file(dir + "/export.log");
  EXPECT_NE(log.find("'ntvarm/joint_command': the omgidl schema does not parse"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir + "/csv/ntvarm_joint_command.csv"));
  std::ifstream csv(dir + "/csv/ntvarm_joint_state.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 201u);
  // Strings with commas and quotes are quoted cells.
  EXPECT_NE(testing::read_file(dir + "/csv/ntvarm_node_status.csv").find("\"node, \"\"quoted\"\" 80\""),
            std::string::npos);
  EXPECT_EQ(testing::run_recorder({"info", dir + "/in.mcap"}, dir, "info", &out), 3);
  EXPECT_NE(out.find("cannot be decoded"), std::string::npos) << out;
}

// A string field that is not UTF-8 (a rogue's node name) is written to the CSV as valid UTF-8: U+FFFD for
// each byte that does not belong to a valid sequence (issue 19: the raw bytes went through).
TEST(RecorderFiles, CsvStringFieldsAreValidUtf8) {
  const std::string dir = testing::scratch_dir("utf8_csv");
  write_file(dir + "/in.mcap", mcap::Compression::kZstd, std::string(msg::idl_text()), 200,
             "bad \xFF\xC3 \xE2\x82\xAC ");
  std::string out;
  ASSERT_EQ(testing::run_recorder({"export", dir + "/in.mcap", "--csv", dir + "/csv"}, dir, "export", &out),
            0)
      << testing::read_file(dir + "/export.log");
  const std::string csv = testing::read_file(dir + "/csv/ntvarm_node_status.csv");
  // 0xFF is never UTF-8, 0xC3 starts a two-byte sequence that a space cuts short, the euro sign is valid.
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_NE(csv.find("bad " + fffd + fffd + " \xE2\x82\xAC 80"), std::string::npos) << csv;
  // The whole file decodes (a strict check: lead byte, continuation bytes 10xxxxxx, no overlong form).
  for (std::size_t i = 0; i < csv.size();) {
    const auto b = static_cast<unsigned char>(csv[i]);
    const std::size_t n = b < 0x80                     ? 1
                          : (b >> 5) == 6 && b >= 0xC2 ? 2
                          : (b >> 4) == 14             ? 3
                          : (b >> 3) == 30             ? 4
                                                       : 0;
    ASSERT_NE(n, 0u) << "byte " << i << ": " << static_cast<int>(b);
    ASSERT_LE(i + n, csv.size());
    for (std::size_t k = 1; k < n; ++k)
      ASSERT_EQ(static_cast<unsigned char>(csv[i + k]) >> 6, 2) << "byte " << i + k;
    i += n;
  }
}

}  // namespace
}  // namespace ntvarm
