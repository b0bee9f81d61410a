// Writes the small seed files of the fuzz corpus (run by hand; the files are kept in fuzz_corpus/).
#include <cstdio>
#include <string>

#include "mcap_test_data.hpp"
#include "ntvarm/mcap/writer.hpp"

using namespace ntvarm::mcap;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const auto rec = testing::make_recording(24, 3, 24);
  auto write = [&](const std::string& name, Compression c, std::uint64_t chunk) {
    const std::string path = dir + "/" + name;
    {
      Writer w(path, testing::test_options(c, chunk));
      testing::write_recording(w, rec);
      w.add_metadata({"run", {{"robot", "two_link"}}});
      w.add_attachment({1, 2, "a.txt", "text/plain", Bytes{'h', 'i'}});
      w.close();
    }
    return testing::read_file(path);
  };
  write("valid_none.mcap", Compression::kNone, 300);
  write("valid_lz4.mcap", Compression::kLz4, 300);
  const Bytes z = write("valid_zstd.mcap", Compression::kZstd, 300);
  // Truncations: inside a chunk, after the data section, inside the summary.
  testing::write_file(dir + "/truncated_mid.mcap", std::span<const std::uint8_t>(z.data(), z.size() / 3));
  testing::write_file(dir + "/truncated_tail.mcap", std::span<const std::uint8_t>(z.data(), z.size() - 30));
  testing::write_file(dir + "/truncated_header.mcap", std::span<const std::uint8_t>(z.data(), 20));
  return 0;
}
