// The reader over every fuzz corpus file, every prefix of one, and many single-byte corruptions: each input
// either opens (then every read path runs without throwing, damage reported as issues) or is refused at open
// with a named "not MCAP" error. An exception of any other kind fails the test (mcap_exercise.hpp); a crash
// or a hang fails it through CTest. The same run under AddressSanitizer and UBSan: tests/sanitizers.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "mcap_exercise.hpp"
#include "mcap_test_data.hpp"

namespace ntvarm::mcap {
namespace {

std::vector<std::filesystem::path> corpus() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(NTVARM_MCAP_CORPUS_DIR)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Opened, or refused with a named error: the only two outcomes allowed.
void expect_read_or_refused(const testing::Exercised& e) {
  if (!e.opened) {
    EXPECT_TRUE(testing::is_named_refusal(e.refusal)) << e.refusal;
  }
}

// The valid seeds: mcap_corpus_writer.cpp writes make_recording(24, 3, 24) into each.
constexpr std::uint64_t kSeedMessages = 24;

TEST(FuzzCorpus, EveryFileReadsOrIsRefusedByName) {
  const auto files = corpus();
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Bytes b = testing::read_file(f);
    for (const bool scan : {false, true}) {
      const testing::Exercised e = testing::exercise_reader(b, scan);
      expect_read_or_refused(e);
      const std::string name = f.filename().string();
      if (name.starts_with("valid_")) {
        EXPECT_TRUE(e.opened);
        EXPECT_EQ(e.messages, kSeedMessages) << (scan ? "scan" : "indexed");
        EXPECT_EQ(e.issues, 0u);
      }
      if (name == "truncated_header.mcap") {
        EXPECT_EQ(e.messages, 0u);
      }
      // Cut inside a chunk: reported either way. Cut inside the summary: the data section a scan reads is
      // whole, only the summary-trusting read sees (and reports) the damage.
      if (name == "truncated_mid.mcap" || (name == "truncated_tail.mcap" && !scan)) {
        EXPECT_TRUE(e.opened);
        EXPECT_GT(e.issues, 0u);
        EXPECT_LE(e.messages, kSeedMessages);
      }
    }
  }
}

TEST(FuzzCorpus, EveryPrefixOfTheValidSeedReadsOrIsRefused) {
  const Bytes b = testing::read_file(std::filesystem::path(NTVARM_MCAP_CORPUS_DIR) / "valid_zstd.mcap");
  ASSERT_GT(b.size(), 100u);
  std::uint64_t previous = 0;
  for (std::size_t len = 0; len <= b.size(); ++len) {
    SCOPED_TRACE(len);
    const testing::Exercised e = testing::exercise_reader(std::span<const std::uint8_t>(b.data(), len), true);
    expect_read_or_refused(e);
    // Shorter than the magic: refused. A scan never finds more messages in a shorter prefix of one file.
    if (len < 8) {
      EXPECT_FALSE(e.opened);
    }
    EXPECT_LE(e.messages, kSeedMessages);
    EXPECT_GE(e.messages, previous);
    previous = e.messages;
  }
  EXPECT_EQ(previous, kSeedMessages);
}

TEST(FuzzCorpus, SingleByteCorruptionsReadOrAreRefused) {
  std::mt19937 rng(1234);
  std::uint64_t opened = 0, runs = 0;
  for (const auto& f : corpus()) {
    const Bytes original = testing::read_file(f);
    if (original.size() < 16) continue;
    for (int i = 0; i < 300; ++i) {
      Bytes b = original;
      b[8 + rng() % (b.size() - 8)] = static_cast<std::uint8_t>(rng());
      const testing::Exercised e = testing::exercise_reader(b, (i & 1) != 0);
      expect_read_or_refused(e);
      opened += e.opened ? 1 : 0;
      ++runs;
    }
  }
  // The magic (bytes 0-7) is never touched: every corrupted file opens.
  EXPECT_EQ(opened, runs);
}

}  // namespace
}  // namespace ntvarm::mcap
