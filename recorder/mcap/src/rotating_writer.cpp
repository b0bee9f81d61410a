#include "ntvarm/mcap/rotating_writer.hpp"

#include <cstdio>

namespace ntvarm::mcap {

RotatingWriter::RotatingWriter(std::string prefix, WriterOptions writer_options, RotationOptions rotation,
                               ClosedCallback on_closed)
    : prefix_(std::move(prefix)),
      writer_options_(std::move(writer_options)),
      rotation_(rotation),
      on_closed_(std::move(on_closed)) {
  open_next();
}

RotatingWriter::~RotatingWriter() {
  try {
    close();
  } catch (...) {
    // A destructor cannot report; close() explicitly to see the error.
  }
}

void RotatingWriter::open_next() {
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "_%03zu.mcap", files_.size() + 1);
  files_.push_back(prefix_ + suffix);
  writer_ = std::make_unique<Writer>(files_.back(), writer_options_);
  // Same order, so the same ids as in the previous files.
  for (const auto& s : schemas_) writer_->add_schema(s.name, s.encoding, s.data);
  for (const auto& c : channels_) writer_->add_channel(c.topic, c.schema_id, c.encoding, c.metadata);
  has_first_time_ = false;
  messages_in_file_ = 0;
}

std::uint16_t RotatingWriter::add_schema(const std::string& name, const std::string& encoding,
                                         std::span<const std::uint8_t> data) {
  const std::uint16_t id = writer_->add_schema(name, encoding, data);
  schemas_.push_back({name, encoding, Bytes(data.begin(), data.end())});
  return id;
}

std::uint16_t RotatingWriter::add_channel(const std::string& topic, std::uint16_t schema_id,
                                          const std::string& message_encoding, const KeyValueMap& metadata) {
  const std::uint16_t id = writer_->add_channel(topic, schema_id, message_encoding, metadata);
  channels_.push_back({topic, schema_id, message_encoding, metadata});
  return id;
}

void RotatingWriter::write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time,
                           Timestamp publish_time, std::span<const std::uint8_t> data) {
  if (messages_in_file_ > 0) {
    const bool too_big = rotation_.max_file_bytes > 0 &&
                         writer_->bytes_written() + data.size() + 31 > rotation_.max_file_bytes;
    const bool too_long = rotation_.max_file_duration > 0 && has_first_time_ && log_time >= first_time_ &&
                          log_time - first_time_ >= rotation_.max_file_duration;
    if (too_big || too_long) rotate();
  }
  writer_->write(channel_id, sequence, log_time, publish_time, data);
  if (!has_first_time_) {
    has_first_time_ = true;
    first_time_ = log_time;
  }
  ++messages_in_file_;
}

void RotatingWriter::rotate() {
  writer_->close();
  const std::string closed = writer_->path();
  writer_.reset();
  open_next();
  if (on_closed_) on_closed_(closed);
}

void RotatingWriter::flush() { writer_->flush(); }

void RotatingWriter::close() {
  if (!writer_) return;
  writer_->close();
  const std::string closed = writer_->path();
  writer_.reset();
  if (on_closed_) on_closed_(closed);
}

const std::string& RotatingWriter::current_path() const { return files_.back(); }
const std::vector<std::string>& RotatingWriter::files() const { return files_; }

}  // namespace ntvarm::mcap
