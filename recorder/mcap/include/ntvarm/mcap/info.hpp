#pragma once
// A "rosbag info"-like summary of an MCAP file: topics, types, counts, time span, chunk compression.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap {

struct TopicInfo {
  std::string topic;
  std::uint16_t channel_id = 0;
  std::string schema_name;
  std::string schema_encoding;
  std::string message_encoding;
  std::uint64_t message_count = 0;
};

struct CompressionInfo {
  std::uint64_t chunks = 0;
  std::uint64_t compressed_bytes = 0;
  std::uint64_t uncompressed_bytes = 0;
};

struct FileInfo {
  Header header;
  bool indexed = false;
  std::uint64_t message_count = 0;
  Timestamp start_time = 0;
  Timestamp end_time = 0;
  std::uint64_t chunk_count = 0;
  std::uint64_t attachment_count = 0;
  std::uint64_t metadata_count = 0;
  std::vector<TopicInfo> topics;                       // by channel id
  std::map<std::string, CompressionInfo> compression;  // "" = uncompressed chunks
  std::vector<Issue> issues;
};

// Multi-line human-readable text.
std::string format_info(const FileInfo& info);

}  // namespace ntvarm::mcap
