#pragma once
// Drives every read path of the MCAP reader over arbitrary bytes; shared by the fuzzer and the corpus test.
// The reader may refuse bytes only when opening them, and only as "not MCAP" (a named std::runtime_error);
// once open, damage is reported as issues and nothing throws. Anything else escapes: the test fails on it,
// the fuzzer aborts on it.
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ntvarm/mcap/info.hpp"
#include "ntvarm/mcap/reader.hpp"

namespace ntvarm::mcap::testing {

struct Exercised {
  bool opened = false;
  std::string refusal;  // why open refused the bytes (empty when opened)
  std::uint64_t messages = 0;
  std::uint64_t issues = 0;
};

// The refusals Reader::open may give: the bytes do not start like an MCAP file.
inline bool is_named_refusal(std::string_view what) {
  return what.starts_with("not an MCAP file: ") || what.starts_with("unsupported MCAP major version byte ");
}

inline Exercised exercise_reader(std::span<const std::uint8_t> bytes, bool force_scan) {
  ReaderOptions options;
  options.force_scan = force_scan;
  options.max_chunk_uncompressed_bytes = 16u << 20;  // keeps a fuzz run's memory small
  Exercised out;
  std::optional<Reader> opened;
  try {
    opened.emplace(Reader::from_bytes(bytes, options));
  } catch (const std::runtime_error& e) {
    if (!is_named_refusal(e.what())) throw;
    out.refusal = e.what();
    return out;
  }
  Reader& reader = *opened;
  out.opened = true;
  (void)format_info(reader.info());
  std::uint64_t sum = 0;
  reader.for_each_message({}, ReadOrder::kLogTime, [&](const MessageView& m) {
    ++out.messages;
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
  out.issues = reader.issues().size();
  return out;
}

}  // namespace ntvarm::mcap::testing
