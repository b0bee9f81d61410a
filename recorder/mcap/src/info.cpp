#include "ntvarm/mcap/info.hpp"

#include <cstdio>
#include <sstream>

namespace ntvarm::mcap {

std::string format_info(const FileInfo& info) {
  std::ostringstream o;
  auto seconds = [](Timestamp t) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9f", static_cast<double>(t) * 1e-9);
    return std::string(buf);
  };
  o << "library:     " << info.header.library << "\n";
  o << "profile:     " << info.header.profile << "\n";
  o << "indexed:     " << (info.indexed ? "yes (summary section)" : "no (linear scan)") << "\n";
  o << "messages:    " << info.message_count << "\n";
  if (info.message_count > 0) {
    o << "start:       " << seconds(info.start_time) << " s\n";
    o << "end:         " << seconds(info.end_time) << " s\n";
    o << "duration:    " << seconds(info.end_time - info.start_time) << " s\n";
  }
  o << "chunks:      " << info.chunk_count << "\n";
  for (const auto& [name, c] : info.compression) {
    const double ratio = c.uncompressed_bytes ? 100.0 * static_cast<double>(c.compressed_bytes) /
                                                    static_cast<double>(c.uncompressed_bytes)
                                              : 0.0;
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-6s %llu chunks, %llu -> %llu bytes (%.1f%%)\n",
                  name.empty() ? "none" : name.c_str(), static_cast<unsigned long long>(c.chunks),
                  static_cast<unsigned long long>(c.uncompressed_bytes),
                  static_cast<unsigned long long>(c.compressed_bytes), ratio);
    o << buf;
  }
  o << "attachments: " << info.attachment_count << "\n";
  o << "metadata:    " << info.metadata_count << "\n";
  o << "topics:\n";
  for (const auto& t : info.topics) {
    o << "  " << t.topic << "  " << t.message_count << " msgs  [" << t.schema_name << " ("
      << t.schema_encoding << "), " << t.message_encoding << "]\n";
  }
  if (!info.issues.empty()) {
    o << "issues:\n";
    for (const auto& i : info.issues) o << "  @" << i.offset << ": " << i.message << "\n";
  }
  return o.str();
}

}  // namespace ntvarm::mcap
