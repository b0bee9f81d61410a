// Round trips through the MCAP writer and reader: every compression, statistics, summary, filters, order.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "mcap_test_data.hpp"
#include "ntvarm/mcap/info.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/writer.hpp"

namespace ntvarm::mcap {
namespace {

using testing::make_recording;
using testing::Recording;
using testing::same_message;

void expect_same(const std::vector<Message>& got, const std::vector<Message>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_TRUE(same_message(got[i], want[i]))
        << "message " << i << " differs (sequence " << got[i].header.sequence << " vs "
        << want[i].header.sequence << ")";
  }
}

std::vector<Message> by_log_time(std::vector<Message> m) {
  std::stable_sort(m.begin(), m.end(),
                   [](const Message& a, const Message& b) { return a.header.log_time < b.header.log_time; });
  return m;
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

}  // namespace

void PrintTo(Compression c, std::ostream* os) {
  *os << (c == Compression::kNone ? "none" : compression_name(c));
}

namespace {

TEST_P(RoundTrip, EveryMessageSchemaChannelAndStatisticSurvives) {
  const auto dir = testing::temp_dir("roundtrip");
  const auto path = (dir / "rt.mcap").string();
  const Recording rec = make_recording(5000, 42);
  Statistics written;
  {
    Writer w(path, testing::test_options(GetParam(), 16 * 1024));
    testing::write_recording(w, rec);
    w.close();
    written = w.statistics();
  }

  for (bool scan : {false, true}) {
    SCOPED_TRACE(scan ? "linear scan" : "indexed read");
    ReaderOptions ro;
    ro.force_scan = scan;
    Reader r = Reader::open(path, ro);
    EXPECT_EQ(r.indexed(), !scan);
    EXPECT_TRUE(r.issues().empty()) << r.issues().front().message;
    EXPECT_EQ(r.header().profile, "ntvarm");

    ASSERT_EQ(r.schemas().size(), rec.schemas.size());
    for (const auto& s : rec.schemas) {
      const Schema& got = r.schemas().at(s.id);
      EXPECT_EQ(got.name, s.name);
      EXPECT_EQ(got.encoding, s.encoding);
      EXPECT_EQ(got.data, s.data);
    }
    ASSERT_EQ(r.channels().size(), rec.channels.size());
    for (const auto& c : rec.channels) {
      const Channel& got = r.channels().at(c.id);
      EXPECT_EQ(got.topic, c.topic);
      EXPECT_EQ(got.schema_id, c.schema_id);
      EXPECT_EQ(got.message_encoding, "cdr");
      EXPECT_EQ(got.metadata, c.metadata);
    }

    const Statistics& st = r.statistics();
    EXPECT_EQ(st.message_count, rec.messages.size());
    EXPECT_EQ(st.schema_count, 2u);
    EXPECT_EQ(st.channel_count, 3u);
    EXPECT_EQ(st.chunk_count, written.chunk_count);
    EXPECT_EQ(r.chunk_indexes().size(), written.chunk_count);
    // 5000 messages of 0..300 bytes (~180 kB uncompressed with headers) in 16 kB chunks: at least 10 chunks.
    EXPECT_GE(st.chunk_count, 10u);
    const auto [lo, hi] = std::minmax_element(rec.messages.begin(), rec.messages.end(), [](auto& a, auto& b) {
      return a.header.log_time < b.header.log_time;
    });
    EXPECT_EQ(st.message_start_time, lo->header.log_time);
    EXPECT_EQ(st.message_end_time, hi->header.log_time);
    for (std::uint16_t ch = 0; ch < 3; ++ch) {
      const auto n = std::count_if(rec.messages.begin(), rec.messages.end(),
                                   [&](const Message& m) { return m.header.channel_id == ch; });
      EXPECT_EQ(st.channel_message_counts.at(ch), static_cast<std::uint64_t>(n));
    }

    expect_same(r.read_messages({}, ReadOrder::kFile), rec.messages);
    // Ties in log time keep file order, so log-time order is the stable sort of the write order.
    expect_same(r.read_messages({}, ReadOrder::kLogTime), by_log_time(rec.messages));

    ReadFilter f;
    f.start_time = rec.messages[1000].header.log_time;
    f.end_time = rec.messages[3000].header.log_time;
    f.topics = {"/arm/torque", "/raw"};
    std::vector<Message> want;
    for (const auto& m : rec.messages) {
      if (m.header.log_time >= *f.start_time && m.header.log_time < *f.end_time && m.header.channel_id != 0) {
        want.push_back(m);
      }
    }
    ASSERT_GT(want.size(), 1000u);
    expect_same(r.read_messages(f, ReadOrder::kLogTime), by_log_time(want));
    expect_same(r.read_messages(f, ReadOrder::kFile), want);

    const FileInfo info = r.info();
    EXPECT_EQ(info.message_count, 5000u);
    ASSERT_EQ(info.topics.size(), 3u);
    EXPECT_EQ(info.topics[0].topic, "/arm/joint_state");
    EXPECT_EQ(info.topics[0].schema_name, "ntvarm::JointState");
    EXPECT_EQ(info.topics[0].message_count, st.channel_message_counts.at(0));
    ASSERT_EQ(info.compression.size(), 1u);
    EXPECT_EQ(info.compression.begin()->first, std::string(compression_name(GetParam())));
    EXPECT_EQ(info.compression.begin()->second.chunks, written.chunk_count);
    EXPECT_NE(format_info(info).find("/arm/torque"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const auto& info) {
                           return info.param == Compression::kNone
                                      ? std::string("none")
                                      : std::string(compression_name(info.param));
                         });

TEST(Writer, MetadataAndAttachmentsRoundTrip) {
  const auto dir = testing::temp_dir("meta");
  const auto path = (dir / "m.mcap").string();
  {
    Writer w(path, testing::test_options(Compression::kZstd, 1024));
    const auto ch = w.add_channel("/x", 0, "cdr");
    const Bytes payload{1, 2, 3};
    w.write(ch, 0, 10, 10, payload);
    w.add_metadata({"run", {{"robot", "two_link"}, {"git", "abc"}}});
    w.add_attachment({5, 4, "config.yaml", "text/yaml", Bytes{'a', ':', ' ', '1'}});
    w.close();
  }
  for (bool scan : {false, true}) {
    ReaderOptions ro;
    ro.force_scan = scan;
    Reader r = Reader::open(path, ro);
    const auto md = r.metadata();
    ASSERT_EQ(md.size(), 1u);
    EXPECT_EQ(md[0].name, "run");
    EXPECT_EQ(md[0].metadata.at("robot"), "two_link");
    const auto at = r.attachments();
    ASSERT_EQ(at.size(), 1u);
    EXPECT_EQ(at[0].name, "config.yaml");
    EXPECT_EQ(at[0].media_type, "text/yaml");
    EXPECT_EQ(at[0].log_time, 5u);
    EXPECT_EQ(at[0].create_time, 4u);
    EXPECT_EQ(at[0].data, (Bytes{'a', ':', ' ', '1'}));
    EXPECT_EQ(r.statistics().metadata_count, 1u);
    EXPECT_EQ(r.statistics().attachment_count, 1u);
    EXPECT_TRUE(r.issues().empty());
  }
  std::filesystem::remove_all(dir);
}

TEST(Writer, OpenChunkReachesTheFileWithinItsDurationWithoutFurtherWrites) {
  const auto dir = testing::temp_dir("deadline");
  const auto path = (dir / "d.mcap").string();
  WriterOptions o = testing::test_options(Compression::kLz4, 1 << 30);
  o.max_chunk_duration = std::chrono::milliseconds(100);
  o.background_flush = true;
  Writer w(path, o);
  const auto ch = w.add_channel("/x", 0, "cdr");
  const Bytes payload(100, 7);
  w.write(ch, 1, 1, 1, payload);
  // The deadline is 100 ms; allow up to 2 s of scheduling delay on a loaded 2-core machine.
  std::size_t seen = 0;
  for (int i = 0; i < 200 && seen == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    seen = Reader::open(path).read_messages().size();
  }
  EXPECT_EQ(seen, 1u);
  w.close();
  Reader r = Reader::open(path);
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.read_messages().size(), 1u);
  std::filesystem::remove_all(dir);
}

TEST(Writer, RejectsUnknownChannelAndSchema) {
  const auto dir = testing::temp_dir("reject");
  Writer w((dir / "x.mcap").string(), testing::test_options(Compression::kNone, 1024));
  EXPECT_THROW(w.add_channel("/a", 3, "cdr"), std::invalid_argument);
  const Bytes b{1};
  EXPECT_THROW(w.write(0, 0, 0, 0, b), std::invalid_argument);
  w.close();
  EXPECT_THROW(w.write(0, 0, 0, 0, b), std::logic_error);
  std::filesystem::remove_all(dir);
}

TEST(Reader, RejectsWhatIsNotMcap) {
  const Bytes text{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  EXPECT_THROW(Reader::from_bytes(text), std::runtime_error);
  EXPECT_THROW(Reader::from_bytes(Bytes{0x89, 'M'}), std::runtime_error);
  EXPECT_THROW(Reader::open("/nonexistent/file.mcap"), std::runtime_error);
}

}  // namespace
}  // namespace ntvarm::mcap
