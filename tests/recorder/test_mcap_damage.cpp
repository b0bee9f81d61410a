// Truncated, killed and corrupted MCAP files: what survives, what is reported, and recover().
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "mcap_test_data.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/recover.hpp"
#include "ntvarm/mcap/writer.hpp"

namespace ntvarm::mcap {
namespace {

using testing::Recording;
using testing::same_message;

bool has_issue(const std::vector<Issue>& issues, const std::string& text,
               std::optional<std::uint64_t> offset = std::nullopt) {
  return std::any_of(issues.begin(), issues.end(), [&](const Issue& i) {
    return i.message.find(text) != std::string::npos && (!offset || i.offset == *offset);
  });
}

std::string all_issues(const std::vector<Issue>& issues) {
  std::string s;
  for (const auto& i : issues) s += "@" + std::to_string(i.offset) + ": " + i.message + "\n";
  return s;
}

// A small multi-chunk file, its chunks, and how many messages the chunks up to each one hold.
struct SmallFile {
  Recording rec;
  Bytes bytes;
  std::vector<ChunkIndex> chunks;
  std::vector<std::size_t> messages_through;  // messages in chunks 0..i
};

constexpr std::uint64_t kMessageRecordOverhead = 9 + 2 + 4 + 8 + 8;  // prefix + fixed Message fields

SmallFile make_small_file(const std::filesystem::path& dir, Compression c, std::size_t messages = 60,
                          std::uint64_t chunk_size = 400) {
  SmallFile f;
  f.rec = testing::make_recording(messages, 7, 40);
  const auto path = dir / "small.mcap";
  {
    Writer w(path.string(), testing::test_options(c, chunk_size));
    testing::write_recording(w, f.rec);
    w.close();
  }
  f.bytes = testing::read_file(path);
  f.chunks = Reader::open(path.string()).chunk_indexes();
  // The writer closes a chunk once its uncompressed records reach chunk_size: replay that rule.
  std::uint64_t fill = 0;
  for (std::size_t i = 0; i < f.rec.messages.size(); ++i) {
    fill += kMessageRecordOverhead + f.rec.messages[i].data.size();
    if (fill >= chunk_size || i + 1 == f.rec.messages.size()) {
      f.messages_through.push_back(i + 1);
      fill = 0;
    }
  }
  return f;
}

std::vector<Message> prefix(const Recording& r, std::size_t n) {
  return std::vector<Message>(r.messages.begin(), r.messages.begin() + static_cast<std::ptrdiff_t>(n));
}

void expect_messages(const std::vector<Message>& got, const std::vector<Message>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_TRUE(same_message(got[i], want[i])) << "message " << i;
}

TEST(Truncation, EveryPrefixKeepsEveryCompleteChunkAndRecovers) {
  const auto dir = testing::temp_dir("trunc");
  const SmallFile f = make_small_file(dir, Compression::kZstd);
  ASSERT_EQ(f.chunks.size(), f.messages_through.size());
  ASSERT_GE(f.chunks.size(), 5u);
  const auto out = (dir / "recovered.mcap").string();
  const auto cut = (dir / "cut.mcap").string();

  std::size_t recovered_files = 0;
  for (std::size_t len = 0; len <= f.bytes.size(); ++len) {
    SCOPED_TRACE("prefix of " + std::to_string(len) + " bytes of " + std::to_string(f.bytes.size()));
    const std::span<const std::uint8_t> part(f.bytes.data(), len);
    if (len < kMagic.size()) {
      EXPECT_THROW(Reader::from_bytes(part), std::runtime_error);
      continue;
    }
    std::size_t expected = 0;
    for (std::size_t c = 0; c < f.chunks.size(); ++c) {
      if (f.chunks[c].chunk_start_offset + f.chunks[c].chunk_length <= len) expected = f.messages_through[c];
    }
    Reader r = Reader::from_bytes(part);
    const auto got = r.read_messages({}, ReadOrder::kFile);
    expect_messages(got, prefix(f.rec, expected));
    if (len < f.bytes.size()) {
      EXPECT_FALSE(r.indexed());
      EXPECT_FALSE(r.issues().empty());
    } else {
      EXPECT_TRUE(r.indexed());
      EXPECT_TRUE(r.issues().empty()) << all_issues(r.issues());
    }

    // Unlink instead of truncating: ext4 flushes a file that is truncated and rewritten (auto_da_alloc).
    std::filesystem::remove(cut);
    std::filesystem::remove(out);
    testing::write_file(cut, part);
    RecoverOptions ro;
    ro.sync = false;  // thousands of fdatasyncs would dominate the test
    const RecoverReport report = recover(cut, out, ro);
    EXPECT_EQ(report.messages, expected);
    Reader back = Reader::open(out);
    EXPECT_TRUE(back.indexed());
    EXPECT_TRUE(back.issues().empty()) << all_issues(back.issues());
    EXPECT_EQ(back.statistics().message_count, expected);
    expect_messages(back.read_messages({}, ReadOrder::kFile), prefix(f.rec, expected));
    ++recovered_files;
  }
  EXPECT_EQ(recovered_files, f.bytes.size() + 1 - kMagic.size());
  std::filesystem::remove_all(dir);
}

TEST(Truncation, KillMinus9LosesOnlyTheOpenChunk) {
  const auto dir = testing::temp_dir("kill");
  const auto path = (dir / "killed.mcap").string();
  const Recording rec = testing::make_recording(3000, 11, 200);
  const std::size_t closed = 2000;  // messages written before the last explicit flush()

  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    WriterOptions o = testing::test_options(Compression::kLz4, 1 << 30);  // only flush() closes a chunk
    o.sync = SyncPolicy::kEveryChunk;
    Writer w(path, o);
    for (const auto& s : rec.schemas) w.add_schema(s.name, s.encoding, s.data);
    for (const auto& c : rec.channels) w.add_channel(c.topic, c.schema_id, c.message_encoding, c.metadata);
    for (std::size_t i = 0; i < rec.messages.size(); ++i) {
      const auto& m = rec.messages[i];
      w.write(m.header.channel_id, m.header.sequence, m.header.log_time, m.header.publish_time, m.data);
      if ((i + 1) % 500 == 0 && i + 1 <= closed) w.flush();
    }
    const char byte = 1;
    if (::write(ready[1], &byte, 1) != 1) ::_exit(2);
    ::pause();  // killed here with the last 1000 messages in the open chunk
    ::_exit(0);
  }
  ::close(ready[1]);
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));

  Reader r = Reader::open(path);
  EXPECT_FALSE(r.indexed());
  EXPECT_TRUE(has_issue(r.issues(), "no footer")) << all_issues(r.issues());
  EXPECT_EQ(r.chunk_indexes().size(), closed / 500);
  expect_messages(r.read_messages({}, ReadOrder::kFile), prefix(rec, closed));
  EXPECT_EQ(r.channels().size(), 3u);

  const auto out = (dir / "recovered.mcap").string();
  EXPECT_EQ(recover(path, out).messages, closed);
  Reader back = Reader::open(out);
  EXPECT_TRUE(back.indexed());
  EXPECT_TRUE(back.issues().empty()) << all_issues(back.issues());
  expect_messages(back.read_messages({}, ReadOrder::kFile), prefix(rec, closed));
  std::filesystem::remove_all(dir);
}

// Messages of every chunk except `lost`.
std::vector<Message> without_chunk(const SmallFile& f, std::size_t lost) {
  std::vector<Message> out;
  for (std::size_t c = 0; c < f.chunks.size(); ++c) {
    if (c == lost) continue;
    const std::size_t begin = c == 0 ? 0 : f.messages_through[c - 1];
    for (std::size_t i = begin; i < f.messages_through[c]; ++i) out.push_back(f.rec.messages[i]);
  }
  return out;
}

void check_damaged(const SmallFile& f, const Bytes& damaged, std::size_t lost,
                   const std::string& expected_issue, const std::filesystem::path& dir,
                   bool indexed_read_too = true) {
  const auto want = without_chunk(f, lost);
  const std::uint64_t offset = f.chunks[lost].chunk_start_offset;
  for (bool scan : {false, true}) {
    if (!scan && !indexed_read_too) continue;
    SCOPED_TRACE(scan ? "linear scan" : "indexed read");
    ReaderOptions ro;
    ro.force_scan = scan;
    Reader r = Reader::from_bytes(damaged, ro);
    EXPECT_EQ(r.indexed(), !scan);
    expect_messages(r.read_messages({}, ReadOrder::kFile), want);
    EXPECT_TRUE(has_issue(r.issues(), expected_issue, offset)) << all_issues(r.issues());
  }
  const auto in = dir / "damaged.mcap";
  const auto out = (dir / "recovered.mcap").string();
  testing::write_file(in, damaged);
  const RecoverReport report = recover(in.string(), out);
  EXPECT_EQ(report.messages, want.size());
  EXPECT_TRUE(has_issue(report.issues, expected_issue, offset));
  Reader back = Reader::open(out);
  EXPECT_TRUE(back.indexed());
  EXPECT_TRUE(back.issues().empty()) << all_issues(back.issues());
  expect_messages(back.read_messages({}, ReadOrder::kFile), want);
}

// Offset of the compressed records inside a chunk record: prefix, 3 u64 + u32 fields, the compression string,
// then the u64 records length.
std::uint64_t records_offset(const ChunkIndex& c) {
  return c.chunk_start_offset + 9 + 28 + 4 + c.compression.size() + 8;
}

TEST(Corruption, ChunkWithBadCrcIsSkippedAndReported) {
  const auto dir = testing::temp_dir("crc");
  const SmallFile f = make_small_file(dir, Compression::kNone);
  Bytes damaged = f.bytes;
  const ChunkIndex& c = f.chunks[2];
  damaged[records_offset(c) + c.compressed_size / 2] ^= 0x40;  // a payload byte: records still parse
  check_damaged(f, damaged, 2, "CRC mismatch", dir);
  std::filesystem::remove_all(dir);
}

TEST(Corruption, DamagedZstdChunkIsSkippedAndReported) {
  const auto dir = testing::temp_dir("zstd");
  const SmallFile f = make_small_file(dir, Compression::kZstd);
  Bytes damaged = f.bytes;
  const ChunkIndex& c = f.chunks[3];
  for (std::uint64_t i = 4; i < c.compressed_size; i += 7) damaged[records_offset(c) + i] ^= 0xA5;
  check_damaged(f, damaged, 3, "chunk skipped", dir);
  std::filesystem::remove_all(dir);
}

TEST(Corruption, UnknownCompressionLosesOnlyThatChunk) {
  const auto dir = testing::temp_dir("comp");
  const SmallFile f = make_small_file(dir, Compression::kLz4);
  Bytes damaged = f.bytes;
  const ChunkIndex& c = f.chunks[1];
  const std::uint64_t name_at = c.chunk_start_offset + 9 + 28 + 4;
  ASSERT_EQ(std::memcmp(damaged.data() + name_at, "lz4", 3), 0);
  damaged[name_at + 2] = 'x';
  check_damaged(f, damaged, 1, "unsupported compression 'lzx'", dir);
  std::filesystem::remove_all(dir);
}

TEST(Corruption, CorruptedChunkLengthIsSkippedByResync) {
  const auto dir = testing::temp_dir("len");
  const SmallFile f = make_small_file(dir, Compression::kZstd);
  Bytes damaged = f.bytes;
  const ChunkIndex& c = f.chunks[2];
  for (int i = 0; i < 8; ++i) damaged[c.chunk_start_offset + 1 + i] = 0x7F;  // length far past the end
  check_damaged(f, damaged, 2, "claims", dir, /*indexed_read_too=*/false);
  // The indexed read notices that the record no longer matches its index entry.
  Reader r = Reader::from_bytes(damaged);
  EXPECT_TRUE(r.indexed());
  expect_messages(r.read_messages({}, ReadOrder::kFile), without_chunk(f, 2));
  EXPECT_TRUE(has_issue(r.issues(), "not to its chunk", c.chunk_start_offset)) << all_issues(r.issues());
  std::filesystem::remove_all(dir);
}

TEST(Corruption, DamagedSummaryFallsBackToScan) {
  const auto dir = testing::temp_dir("summary");
  const SmallFile f = make_small_file(dir, Compression::kZstd);
  Bytes damaged = f.bytes;
  damaged[damaged.size() - 8 - 29 - 40] ^= 0x01;  // inside the summary offsets
  Reader r = Reader::from_bytes(damaged);
  EXPECT_FALSE(r.indexed());
  EXPECT_TRUE(has_issue(r.issues(), "summary CRC mismatch")) << all_issues(r.issues());
  expect_messages(r.read_messages({}, ReadOrder::kFile), f.rec.messages);
  EXPECT_EQ(r.statistics().message_count, f.rec.messages.size());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ntvarm::mcap
