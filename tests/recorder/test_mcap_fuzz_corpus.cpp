// The reader over every fuzz corpus file, every prefix of one, and many single-byte corruptions: it must
// neither crash nor throw anything but "not MCAP".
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

TEST(FuzzCorpus, EveryFileReads) {
  const auto files = corpus();
  ASSERT_GE(files.size(), 4u);
  std::uint64_t messages = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Bytes b = testing::read_file(f);
    messages += testing::exercise_reader(b, false);
    messages += testing::exercise_reader(b, true);
  }
  EXPECT_GT(messages, 0u);  // the valid seeds do hold messages
}

TEST(FuzzCorpus, EveryPrefixOfTheValidSeedReads) {
  const Bytes b = testing::read_file(std::filesystem::path(NTVARM_MCAP_CORPUS_DIR) / "valid_zstd.mcap");
  ASSERT_GT(b.size(), 100u);
  for (std::size_t len = 0; len <= b.size(); ++len) {
    testing::exercise_reader(std::span<const std::uint8_t>(b.data(), len), false);
  }
}

TEST(FuzzCorpus, SingleByteCorruptionsRead) {
  std::mt19937 rng(1234);
  for (const auto& f : corpus()) {
    const Bytes original = testing::read_file(f);
    if (original.size() < 16) continue;
    for (int i = 0; i < 300; ++i) {
      Bytes b = original;
      b[8 + rng() % (b.size() - 8)] = static_cast<std::uint8_t>(rng());
      testing::exercise_reader(b, (i & 1) != 0);
    }
  }
}

}  // namespace
}  // namespace ntvarm::mcap
