#pragma once
// Drives every read path of the MCAP reader over arbitrary bytes; shared by the fuzzer and the corpus test.
#include <cstdint>
#include <span>
#include <stdexcept>

#include "ntvarm/mcap/info.hpp"
#include "ntvarm/mcap/reader.hpp"

namespace ntvarm::mcap::testing {

// Returns the number of messages delivered; a bad magic (std::runtime_error from open) yields 0.
inline std::uint64_t exercise_reader(std::span<const std::uint8_t> bytes, bool force_scan) {
  ReaderOptions options;
  options.force_scan = force_scan;
  options.max_chunk_uncompressed_bytes = 16u << 20;  // keeps a fuzz run's memory small
  std::uint64_t count = 0;
  try {
    Reader reader = Reader::from_bytes(bytes, options);
    (void)format_info(reader.info());
    std::uint64_t sum = 0;
    reader.for_each_message({}, ReadOrder::kLogTime, [&](const MessageView& m) {
      ++count;
      for (auto b : m.data) sum += b;
      sum += m.channel.topic.size() + (m.schema ? m.schema->data.size() : 0);
    });
    ReadFilter filter;
    filter.start_time = reader.statistics().message_start_time + 1;
    filter.end_time = reader.statistics().message_end_time;
    if (!reader.channels().empty()) filter.topics.push_back(reader.channels().begin()->second.topic);
    reader.for_each_message(filter, ReadOrder::kFile, [&](const MessageView& m) { sum += m.data.size(); });
    (void)reader.metadata();
    (void)reader.attachments();
    (void)sum;
  } catch (const std::runtime_error&) {
    // Only "not MCAP at all" may throw.
  }
  return count;
}

}  // namespace ntvarm::mcap::testing
