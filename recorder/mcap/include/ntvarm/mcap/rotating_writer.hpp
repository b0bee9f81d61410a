#pragma once
// Splits a recording into <prefix>_001.mcap, <prefix>_002.mcap, ... by file size and/or log-time duration.
// Every file is a complete MCAP file: schemas and channels are declared again (same ids) in each one.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ntvarm/mcap/writer.hpp"

namespace ntvarm::mcap {

struct RotationOptions {
  std::uint64_t max_file_bytes = 0;  // 0: no size limit
  Timestamp max_file_duration = 0;   // ns of log time per file; 0: no duration limit
};

class RotatingWriter {
 public:
  using ClosedCallback = std::function<void(const std::string& closed_path)>;

  RotatingWriter(std::string prefix, WriterOptions writer_options, RotationOptions rotation,
                 ClosedCallback on_closed = {});
  ~RotatingWriter();

  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           std::span<const std::uint8_t> data);
  std::uint16_t add_channel(const std::string& topic, std::uint16_t schema_id,
                            const std::string& message_encoding, const KeyValueMap& metadata = {});
  // Starts the next file first when this message would exceed a limit of the current one.
  void write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time, Timestamp publish_time,
             std::span<const std::uint8_t> data);
  // Closes the current file and starts the next one now (e.g. on the recorder's request).
  void rotate();
  void flush();
  void close();

  const std::string& current_path() const;
  const std::vector<std::string>& files() const;  // every file started so far, in order

 private:
  void open_next();

  struct SchemaDef {
    std::string name, encoding;
    Bytes data;
  };
  struct ChannelDef {
    std::string topic;
    std::uint16_t schema_id;
    std::string encoding;
    KeyValueMap metadata;
  };
  std::string prefix_;
  WriterOptions writer_options_;
  RotationOptions rotation_;
  ClosedCallback on_closed_;
  std::vector<SchemaDef> schemas_;
  std::vector<ChannelDef> channels_;
  std::vector<std::string> files_;
  std::unique_ptr<Writer> writer_;
  bool has_first_time_ = false;
  Timestamp first_time_ = 0;
  std::uint64_t messages_in_file_ = 0;
};

}  // namespace ntvarm::mcap
