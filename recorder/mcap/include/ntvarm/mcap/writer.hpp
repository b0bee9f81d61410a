#pragma once
// MCAP writer: chunked (zstd, lz4 or uncompressed), message indexes after every chunk, summary section with
// schemas, channels, statistics, chunk/metadata/attachment indexes and summary offsets at close.
//
// Crash safety: every closed chunk is handed to the kernel with write(2) before the writer returns, so a
// kill -9 loses at most the open chunk. A chunk is closed when its uncompressed size reaches `chunk_size`
// or when it has been open for `max_chunk_duration` of wall-clock time (a background thread enforces the
// deadline even when no further message arrives). `sync` adds fdatasync(2) for power-loss durability.
// Schema and Channel records are written straight to the file (outside chunks) so that a damaged chunk
// never hides the definition of a channel used by later chunks.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "ntvarm/mcap/compression.hpp"
#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap {

// What the file holds once a chunk's write(2) has returned: a kill -9 after that keeps at least this much.
struct ChunkWritten {
  std::string path;
  std::uint64_t chunks = 0;                                 // chunks written so far, this one included
  Timestamp message_end_time = 0;                           // the newest log time in this chunk
  std::map<std::string, std::uint64_t> messages_per_topic;  // in every chunk written so far
};

enum class SyncPolicy {
  kNone,        // never fdatasync (the kernel still has every closed chunk: safe against kill -9)
  kOnClose,     // fdatasync once when the file is finished
  kEveryChunk,  // fdatasync after every closed chunk (safe against power loss, costs a disk flush)
};

struct WriterOptions {
  std::string profile = "ntvarm";
  std::string library = "ntvarm_mcap 0.1";
  Compression compression = Compression::kZstd;
  int compression_level = 0;                           // 0: the algorithm's default
  std::uint64_t chunk_size = 1024 * 1024;              // uncompressed bytes that close a chunk
  std::chrono::milliseconds max_chunk_duration{1000};  // wall clock; 0 disables the deadline
  bool background_flush = true;  // a thread closes a chunk at its deadline without waiting for write()
  SyncPolicy sync = SyncPolicy::kOnClose;
  // Called after each chunk's write(2) returned (and its fdatasync, with kEveryChunk), from whichever thread
  // closed it (the background one included), with the writer's lock held: it must not call the writer.
  std::function<void(const ChunkWritten&)> on_chunk_written;
};

// Not copyable; all member functions are safe to call from several threads (one internal mutex).
class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and Header. Throws std::runtime_error on I/O failure.
  explicit Writer(const std::string& path, WriterOptions options = {});
  ~Writer();  // close()s, swallowing errors; call close() explicitly to see them
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;

  // Returns the new schema id (1, 2, ...). `encoding` e.g. "omgidl".
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           std::span<const std::uint8_t> data);
  // Returns the new channel id (0, 1, ...). schema_id 0 = no schema; otherwise it must have been added.
  std::uint16_t add_channel(const std::string& topic, std::uint16_t schema_id,
                            const std::string& message_encoding, const KeyValueMap& metadata = {});
  // Throws std::invalid_argument for an unknown channel, std::runtime_error on I/O failure (also one that
  // happened in the background thread).
  void write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time, Timestamp publish_time,
             std::span<const std::uint8_t> data);
  void add_metadata(const Metadata& metadata);
  void add_attachment(const Attachment& attachment);

  // Closes the open chunk now (writes it and its message indexes; fdatasync if kEveryChunk).
  void flush();
  // Writes the last chunk, Data End, the summary, the footer and the magic. Idempotent.
  void close();

  // Bytes in the file plus what the open chunk will add uncompressed (its records, framing and message
  // indexes): an upper bound of the data section once that chunk is closed.
  std::uint64_t bytes_written() const;
  Statistics statistics() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ntvarm::mcap
