#pragma once
// MCAP reader. Uses the summary section when the file has a valid one (indexed read); otherwise (no footer:
// the writer was killed, or a damaged summary) it scans the data section record by record, re-synchronising
// on the next intact chunk after damage. It never trusts a length field beyond the bytes the file holds,
// checks every CRC, skips (and reports) a chunk that fails, and keeps returning the messages of every intact
// chunk.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap {

// Something wrong found in the file, with the byte offset of the record concerned.
struct Issue {
  std::uint64_t offset = 0;
  std::string message;
};

struct ReaderOptions {
  bool verify_crcs = true;
  bool force_scan = false;  // ignore the summary, scan the data section (what recover() does)
  // Upper bound of one chunk's decompressed size; a chunk claiming more is reported and skipped.
  std::uint64_t max_chunk_uncompressed_bytes = 1ull << 30;
};

enum class ReadOrder { kFile, kLogTime };

struct ReadFilter {
  std::optional<Timestamp> start_time;  // inclusive
  std::optional<Timestamp> end_time;    // exclusive
  std::vector<std::string> topics;      // empty: every topic
};

// Valid only during the callback that receives it.
struct MessageView {
  const Channel& channel;
  const Schema* schema;  // null when the channel has none (or it is unknown)
  MessageHeader header;
  std::span<const std::uint8_t> data;
};

struct FileInfo;

class Reader {
 public:
  // Throws std::runtime_error only when the file cannot be opened or is not MCAP at all (shorter than the
  // magic, or a different magic). Every other problem becomes an Issue and reading goes on.
  static Reader open(const std::string& path, ReaderOptions options = {});
  static Reader from_bytes(std::span<const std::uint8_t> bytes, ReaderOptions options = {});

  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  const Header& header() const;
  bool indexed() const;  // the summary section was present, intact and used
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  // From the summary in an indexed read, counted during the scan otherwise.
  const Statistics& statistics() const;
  // The chunks of the file in file order: from the summary in an indexed read (a damaged one is reported and
  // skipped when read), or the intact ones the scan found.
  const std::vector<ChunkIndex>& chunk_indexes() const;
  // Every problem found so far (at open and during reads), each reported once.
  const std::vector<Issue>& issues() const;

  void for_each_message(const ReadFilter& filter, ReadOrder order,
                        const std::function<void(const MessageView&)>& callback);
  std::vector<Message> read_messages(const ReadFilter& filter = {}, ReadOrder order = ReadOrder::kLogTime);

  std::vector<Metadata> metadata();
  std::vector<Attachment> attachments();

  FileInfo info() const;

 private:
  struct Impl;
  explicit Reader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ntvarm::mcap
