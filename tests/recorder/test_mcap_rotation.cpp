// Splitting a recording into several MCAP files by size and by log-time duration.
#include <gtest/gtest.h>

#include "mcap_test_data.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/rotating_writer.hpp"

namespace ntvarm::mcap {
namespace {

std::vector<Message> read_all(const std::vector<std::string>& files) {
  std::vector<Message> all;
  for (const auto& f : files) {
    Reader r = Reader::open(f);
    EXPECT_TRUE(r.indexed()) << f;
    EXPECT_TRUE(r.issues().empty()) << f;
    EXPECT_EQ(r.channels().size(), 3u) << f;
    EXPECT_EQ(r.schemas().size(), 2u) << f;
    auto m = r.read_messages({}, ReadOrder::kFile);
    all.insert(all.end(), m.begin(), m.end());
  }
  return all;
}

TEST(Rotation, BySizeKeepsEveryFileUnderTheLimitAndLosesNothing) {
  const auto dir = testing::temp_dir("rot_size");
  const auto rec = testing::make_recording(3000, 5, 100);
  std::vector<std::string> closed;
  RotationOptions rot;
  rot.max_file_bytes = 40 * 1024;
  {
    RotatingWriter w((dir / "rec").string(), testing::test_options(Compression::kNone, 4096), rot,
                     [&](const std::string& p) { closed.push_back(p); });
    for (const auto& s : rec.schemas) w.add_schema(s.name, s.encoding, s.data);
    for (const auto& c : rec.channels) w.add_channel(c.topic, c.schema_id, c.message_encoding, c.metadata);
    for (const auto& m : rec.messages) {
      w.write(m.header.channel_id, m.header.sequence, m.header.log_time, m.header.publish_time, m.data);
    }
    w.close();
    EXPECT_EQ(closed, w.files());
  }
  // ~3000 * 81 bytes = 243 kB of uncompressed messages in 40 kB files: at least 6 files.
  ASSERT_GE(closed.size(), 6u);
  EXPECT_EQ(closed[0], (dir / "rec_001.mcap").string());
  for (const auto& f : closed) {
    // The limit bounds the data section; the summary (a chunk index of ~80 bytes per 4 kB chunk) comes on
    // top.
    EXPECT_LE(std::filesystem::file_size(f), rot.max_file_bytes + 2048) << f;
  }
  const auto all = read_all(closed);
  ASSERT_EQ(all.size(), rec.messages.size());
  for (std::size_t i = 0; i < all.size(); ++i) ASSERT_TRUE(testing::same_message(all[i], rec.messages[i]));
  std::filesystem::remove_all(dir);
}

TEST(Rotation, ByDurationSpansAtMostTheLimitPerFile) {
  const auto dir = testing::temp_dir("rot_time");
  const auto rec = testing::make_recording(1000, 6, 20);  // 1 ms apart (+ up to 3 ms jitter): ~1 s in all
  RotationOptions rot;
  rot.max_file_duration = 200'000'000;  // 0.2 s
  std::vector<std::string> files;
  {
    RotatingWriter w((dir / "rec").string(), testing::test_options(Compression::kZstd, 4096), rot);
    for (const auto& s : rec.schemas) w.add_schema(s.name, s.encoding, s.data);
    for (const auto& c : rec.channels) w.add_channel(c.topic, c.schema_id, c.message_encoding, c.metadata);
    for (const auto& m : rec.messages) {
      w.write(m.header.channel_id, m.header.sequence, m.header.log_time, m.header.publish_time, m.data);
    }
    w.close();
    files = w.files();
  }
  // 1 s of messages in 0.2 s files: 5 or 6 files (the jitter can push the boundary).
  EXPECT_GE(files.size(), 5u);
  EXPECT_LE(files.size(), 6u);
  for (const auto& f : files) {
    Reader r = Reader::open(f);
    // The first message of the file opens the window; jittered earlier messages may follow it by < 3 ms.
    EXPECT_LT(r.statistics().message_end_time - r.statistics().message_start_time,
              rot.max_file_duration + 3'000'000);
  }
  EXPECT_EQ(read_all(files).size(), rec.messages.size());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ntvarm::mcap
