// recover() refuses to overwrite its input, and is never worse than the input: every message the reader the
// other verbs use (Reader::open, through the summary when it is intact) exports from a damaged file is in the
// recovered file, on the same topic with the same schema. Checked on mutations of the fuzz corpus's valid
// seeds; the oracle is the input's own export, read before recovering.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <set>
#include <tuple>

#include "mcap_test_data.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/recover.hpp"

namespace ntvarm::mcap {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path("test_scratch") / ("mcap_recover_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

// A message as exported: topic, schema (name, encoding, text), sequence, times, payload.
using Exported = std::tuple<std::string, std::string, std::string, Bytes, std::uint32_t, std::uint64_t,
                            std::uint64_t, Bytes>;

std::set<Exported> exported(const std::string& path, bool scan = false) {
  ReaderOptions o;
  o.force_scan = scan;
  Reader r = Reader::open(path, o);
  std::set<Exported> out;
  r.for_each_message({}, ReadOrder::kFile, [&](const MessageView& m) {
    out.insert({m.channel.topic, m.schema ? m.schema->name : "", m.schema ? m.schema->encoding : "",
                m.schema ? m.schema->data : Bytes{}, m.header.sequence, m.header.log_time,
                m.header.publish_time, Bytes(m.data.begin(), m.data.end())});
  });
  return out;
}

TEST(Recover, RefusesAnOutputThatIsItsInputUnderAnyName) {
  const fs::path dir = scratch("same");
  const fs::path input = dir / "in.mcap";
  fs::copy_file(fs::path(NTVARM_MCAP_CORPUS_DIR) / "truncated_tail.mcap", input);
  const Bytes before = testing::read_file(input);
  fs::create_hard_link(input, dir / "hard.mcap");
  fs::create_symlink(fs::absolute(input), dir / "soft.mcap");
  for (const fs::path& out : {input, dir / "." / "in.mcap", dir / "hard.mcap", dir / "soft.mcap"}) {
    SCOPED_TRACE(out.string());
    try {
      (void)recover(input.string(), out.string());
      ADD_FAILURE() << "recovered into its own input";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("is the input file"), std::string::npos) << e.what();
    }
    EXPECT_EQ(testing::read_file(input), before);  // untouched
  }
  // Another file is fine, and holds what the input's reader exports.
  EXPECT_NO_THROW((void)recover(input.string(), (dir / "out.mcap").string()));
}

TEST(Recover, NeverWorseThanTheInputOnTheMutatedCorpus) {
  const fs::path dir = scratch("mutated");
  std::mt19937 rng(19);
  std::size_t files = 0, opened = 0, scan_alone_short = 0;
  for (const char* seed : {"valid_none.mcap", "valid_lz4.mcap", "valid_zstd.mcap"}) {
    const Bytes original = testing::read_file(fs::path(NTVARM_MCAP_CORPUS_DIR) / seed);
    for (int i = 0; i < 240; ++i) {
      Bytes b = original;
      const int changes = 1 + static_cast<int>(rng() % 3);
      for (int c = 0; c < changes; ++c) b[8 + rng() % (b.size() - 8)] = static_cast<std::uint8_t>(rng());
      const fs::path in = dir / ("in_" + std::to_string(files) + ".mcap");
      const fs::path out = dir / ("out_" + std::to_string(files) + ".mcap");
      testing::write_file(in.string(), b);
      ++files;
      std::set<Exported> before;
      try {
        before = exported(in.string());
      } catch (const std::runtime_error&) {
        continue;  // not openable at all: nothing to keep
      }
      ++opened;
      // The case the union is for: the summary-trusting reader exports what a scan alone does not.
      const std::set<Exported> scanned = exported(in.string(), true);
      if (!std::includes(scanned.begin(), scanned.end(), before.begin(), before.end())) ++scan_alone_short;
      SCOPED_TRACE(in.string());
      ASSERT_NO_THROW((void)recover(in.string(), out.string(), {Compression::kZstd, 1024 * 1024, false}));
      const std::set<Exported> after = exported(out.string());
      std::size_t missing = 0;
      for (const Exported& m : before) missing += after.count(m) == 0 ? 1 : 0;
      EXPECT_EQ(missing, 0u) << "of " << before.size() << " messages the input exports";
      fs::remove(in);
      fs::remove(out);
    }
  }
  std::printf(
      "[ recover  ] %zu mutated files, %zu opened, %zu where a scan alone exports less than the input\n",
      files, opened, scan_alone_short);
  EXPECT_GT(opened, files / 2);
  EXPECT_GT(scan_alone_short, 0u) << "no mutation exercised the summary's copies: the test shows nothing";
}

}  // namespace
}  // namespace ntvarm::mcap
