// Writes sample MCAP files (one per chunk compression) and a JSON sidecar of what each one must contain, for
// the independent check with the reference TypeScript reader (check_mcap_js.mjs).
#include <cstdio>
#include <fstream>
#include <string>

#include "mcap_test_data.hpp"
#include "ntvarm/mcap/writer.hpp"

using namespace ntvarm::mcap;

namespace {

std::string hex(const Bytes& b) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (auto x : b) {
    s += digits[x >> 4];
    s += digits[x & 15];
  }
  return s;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void write_sidecar(const std::string& path, const testing::Recording& rec, const std::string& compression,
                   std::uint64_t chunks) {
  std::ofstream o(path);
  o << "{\"compression\":" << quoted(compression) << ",\"chunk_count\":" << chunks << ",\"schemas\":[";
  for (std::size_t i = 0; i < rec.schemas.size(); ++i) {
    const auto& s = rec.schemas[i];
    o << (i ? "," : "") << "{\"id\":" << s.id << ",\"name\":" << quoted(s.name)
      << ",\"encoding\":" << quoted(s.encoding) << ",\"data\":\"" << hex(s.data) << "\"}";
  }
  o << "],\"channels\":[";
  for (std::size_t i = 0; i < rec.channels.size(); ++i) {
    const auto& c = rec.channels[i];
    o << (i ? "," : "") << "{\"id\":" << c.id << ",\"schema_id\":" << c.schema_id
      << ",\"topic\":" << quoted(c.topic) << ",\"message_encoding\":" << quoted(c.message_encoding)
      << ",\"metadata\":{";
    bool first = true;
    for (const auto& [k, v] : c.metadata) {
      o << (first ? "" : ",") << quoted(k) << ":" << quoted(v);
      first = false;
    }
    o << "}}";
  }
  o << "],\"messages\":[";
  for (std::size_t i = 0; i < rec.messages.size(); ++i) {
    const auto& m = rec.messages[i];
    // Times as strings: they exceed the 2^53 a JSON number holds exactly.
    o << (i ? "," : "") << "{\"channel_id\":" << m.header.channel_id << ",\"sequence\":" << m.header.sequence
      << ",\"log_time\":\"" << m.header.log_time << "\",\"publish_time\":\"" << m.header.publish_time
      << "\",\"data\":\"" << hex(m.data) << "\"}";
  }
  o << "]}\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const std::string name = c == Compression::kNone ? "none" : std::string(compression_name(c));
    // Different seeds per file; big enough for many chunks of each kind.
    const auto rec = testing::make_recording(2000, 100 + static_cast<unsigned>(c), 400);
    const std::string path = dir + "/sample_" + name + ".mcap";
    Statistics stats;
    {
      Writer w(path, testing::test_options(c, 32 * 1024));
      testing::write_recording(w, rec);
      w.add_metadata({"run", {{"robot", "two_link"}}});
      w.close();
      stats = w.statistics();
    }
    write_sidecar(path + ".json", rec, std::string(compression_name(c)), stats.chunk_count);
    std::printf("%s: %llu messages in %u chunks\n", path.c_str(),
                static_cast<unsigned long long>(stats.message_count), stats.chunk_count);
  }
  return 0;
}
