#include "ntvarm/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ntvarm/mcap/crc32.hpp"
#include "record_io.hpp"

namespace ntvarm::mcap {

using Clock = std::chrono::steady_clock;

struct Writer::Impl {
  Impl(const std::string& p, WriterOptions o)
      : path(p), options(std::move(o)), compressor(options.compression, options.compression_level) {}
  ~Impl() {
    stop_flusher();
    if (fd >= 0) ::close(fd);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::string path;
  WriterOptions options;
  Compressor compressor;  // its context lives from chunk to chunk
  int fd = -1;
  bool closed = false;
  std::uint64_t offset = 0;
  std::uint32_t data_crc = crc32_init();  // of every byte before Data End

  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
  Statistics stats;
  std::map<std::uint16_t, std::uint64_t> written_per_channel;  // messages in the chunks written so far

  // The open chunk.
  Bytes chunk;
  std::map<std::uint16_t, detail::IndexEntries> chunk_index_entries;
  Timestamp chunk_start = 0, chunk_end = 0;
  Clock::time_point chunk_deadline;

  std::mutex mutex;
  std::condition_variable wake;
  bool stop_thread = false;
  std::thread flusher;
  std::exception_ptr background_error;

  void write_all(std::span<const std::uint8_t> bytes, bool in_data_section = true) {
    const std::uint8_t* p = bytes.data();
    std::size_t n = bytes.size();
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error("mcap writer: write to " + path + " failed: " + std::strerror(errno));
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    if (in_data_section) data_crc = crc32_update(data_crc, bytes);
    offset += bytes.size();
  }

  void sync() {
    if (::fdatasync(fd) != 0) {
      throw std::runtime_error("mcap writer: fdatasync of " + path + " failed: " + std::strerror(errno));
    }
  }

  void rethrow_background_error() {
    if (background_error) {
      auto e = background_error;
      background_error = nullptr;
      std::rethrow_exception(e);
    }
  }

  void close_chunk() {
    if (chunk.empty()) return;
    const Compression comp = options.compression;
    const Bytes compressed = compressor.compress(chunk);

    detail::ChunkRecord rec;
    rec.message_start_time = chunk_start;
    rec.message_end_time = chunk_end;
    rec.uncompressed_size = chunk.size();
    rec.uncompressed_crc = crc32(chunk);
    rec.compression = std::string(compression_name(comp));
    rec.records = compressed;

    Bytes out;
    out.reserve(compressed.size() + 64 + chunk_index_entries.size() * 32);
    detail::append_chunk(out, rec);
    ChunkIndex ci;
    ci.message_start_time = chunk_start;
    ci.message_end_time = chunk_end;
    ci.chunk_start_offset = offset;
    ci.chunk_length = out.size();
    ci.compression = rec.compression;
    ci.compressed_size = compressed.size();
    ci.uncompressed_size = chunk.size();
    for (auto& [channel, entries] : chunk_index_entries) {
      std::stable_sort(entries.begin(), entries.end());
      ci.message_index_offsets[channel] = offset + out.size();
      detail::append_message_index(out, channel, entries);
    }
    ci.message_index_length = out.size() - ci.chunk_length;

    // One write(2) for the chunk and its indexes: once it returns, a kill -9 cannot lose them.
    write_all(out);
    chunk_indexes.push_back(std::move(ci));
    ++stats.chunk_count;
    for (const auto& [channel, entries] : chunk_index_entries) written_per_channel[channel] += entries.size();
    chunk.clear();
    chunk_index_entries.clear();
    if (options.sync == SyncPolicy::kEveryChunk) sync();
    if (options.on_chunk_written) report_chunk_written();
  }

  void report_chunk_written() const {
    ChunkWritten w{path, stats.chunk_count, chunk_indexes.back().message_end_time, {}};
    for (const auto& [channel, n] : written_per_channel)
      w.messages_per_topic[channels.at(channel).topic] += n;
    options.on_chunk_written(w);
  }

  void run_flusher() {
    std::unique_lock lock(mutex);
    while (!stop_thread) {
      if (chunk.empty()) {
        wake.wait(lock);
        continue;
      }
      if (Clock::now() < chunk_deadline) {
        wake.wait_until(lock, chunk_deadline);
        continue;
      }
      try {
        close_chunk();
      } catch (...) {
        background_error = std::current_exception();
        chunk.clear();
        chunk_index_entries.clear();
      }
    }
  }

  void stop_flusher() {
    {
      std::lock_guard lock(mutex);
      stop_thread = true;
    }
    wake.notify_all();
    if (flusher.joinable()) flusher.join();
  }

  void finish() {
    close_chunk();
    Bytes out;
    detail::append_data_end(out, crc32_final(data_crc));
    write_all(out, false);

    // Summary: groups of records of one opcode each, then one Summary Offset per group.
    const std::uint64_t summary_start = offset;
    Bytes summary;
    std::vector<SummaryOffset> groups;
    auto group = [&](Opcode op, auto&& append_all) {
      const std::size_t begin = summary.size();
      append_all();
      if (summary.size() > begin) groups.push_back({op, summary_start + begin, summary.size() - begin});
    };
    group(Opcode::kSchema, [&] {
      for (const auto& s : schemas) detail::append_schema(summary, s);
    });
    group(Opcode::kChannel, [&] {
      for (const auto& c : channels) detail::append_channel(summary, c);
    });
    group(Opcode::kStatistics, [&] { detail::append_statistics(summary, stats); });
    group(Opcode::kChunkIndex, [&] {
      for (const auto& c : chunk_indexes) detail::append_chunk_index(summary, c);
    });
    group(Opcode::kAttachmentIndex, [&] {
      for (const auto& a : attachment_indexes) detail::append_attachment_index(summary, a);
    });
    group(Opcode::kMetadataIndex, [&] {
      for (const auto& m : metadata_indexes) detail::append_metadata_index(summary, m);
    });
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& g : groups) detail::append_summary_offset(summary, g);

    Footer footer{summary_start, summary_offset_start, 0};
    Bytes tail;
    detail::append_footer(tail, footer);
    // The summary CRC covers the summary, the summary offsets and the footer up to (excluding) the CRC.
    std::uint32_t crc = crc32_update(crc32_init(), summary);
    crc = crc32_update(crc, std::span<const std::uint8_t>(tail).first(tail.size() - 4));
    footer.summary_crc = crc32_final(crc);
    tail.clear();
    detail::append_footer(tail, footer);
    tail.insert(tail.end(), kMagic.begin(), kMagic.end());
    summary.insert(summary.end(), tail.begin(), tail.end());
    write_all(summary, false);
    if (options.sync != SyncPolicy::kNone) sync();
  }
};

Writer::Writer(const std::string& path, WriterOptions options)
    : impl_(std::make_unique<Impl>(path, options)) {
  impl_->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl_->fd < 0) {
    throw std::runtime_error("mcap writer: cannot create " + path + ": " + std::strerror(errno));
  }
  Bytes out(kMagic.begin(), kMagic.end());
  detail::append_header(out, Header{impl_->options.profile, impl_->options.library});
  impl_->write_all(out);
  if (impl_->options.background_flush && impl_->options.max_chunk_duration.count() > 0) {
    impl_->flusher = std::thread([impl = impl_.get()] { impl->run_flusher(); });
  }
}

Writer::~Writer() {
  if (!impl_) return;
  try {
    close();
  } catch (...) {
    // A destructor cannot report; close() explicitly to see the error.
  }
}

Writer::Writer(Writer&&) noexcept = default;

Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    if (impl_) {
      try {
        close();
      } catch (...) {
        // As in the destructor: the replaced file's error cannot be reported here.
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 std::span<const std::uint8_t> data) {
  std::lock_guard lock(impl_->mutex);
  impl_->rethrow_background_error();
  if (impl_->closed) throw std::logic_error("mcap writer: add_schema after close");
  if (impl_->schemas.size() >= 0xFFFF) throw std::length_error("mcap writer: more than 65535 schemas");
  Schema s{static_cast<std::uint16_t>(impl_->schemas.size() + 1), name, encoding,
           Bytes(data.begin(), data.end())};
  Bytes out;
  detail::append_schema(out, s);
  impl_->write_all(out);
  impl_->schemas.push_back(std::move(s));
  impl_->stats.schema_count = static_cast<std::uint16_t>(impl_->schemas.size());
  return impl_->schemas.back().id;
}

std::uint16_t Writer::add_channel(const std::string& topic, std::uint16_t schema_id,
                                  const std::string& message_encoding, const KeyValueMap& metadata) {
  std::lock_guard lock(impl_->mutex);
  impl_->rethrow_background_error();
  if (impl_->closed) throw std::logic_error("mcap writer: add_channel after close");
  if (schema_id > impl_->schemas.size()) {
    throw std::invalid_argument("mcap writer: channel '" + topic + "' refers to unknown schema id " +
                                std::to_string(schema_id));
  }
  if (impl_->channels.size() >= 0xFFFF) throw std::length_error("mcap writer: more than 65535 channels");
  Channel c{static_cast<std::uint16_t>(impl_->channels.size()), schema_id, topic, message_encoding, metadata};
  Bytes out;
  detail::append_channel(out, c);
  impl_->write_all(out);
  impl_->channels.push_back(std::move(c));
  impl_->stats.channel_count = static_cast<std::uint32_t>(impl_->channels.size());
  return impl_->channels.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time,
                   Timestamp publish_time, std::span<const std::uint8_t> data) {
  std::unique_lock lock(impl_->mutex);
  Impl& s = *impl_;
  s.rethrow_background_error();
  if (s.closed) throw std::logic_error("mcap writer: write after close");
  if (channel_id >= s.channels.size()) {
    throw std::invalid_argument("mcap writer: write on unknown channel id " + std::to_string(channel_id));
  }
  const bool opened = s.chunk.empty();
  if (opened) {
    s.chunk_start = log_time;
    s.chunk_end = log_time;
    s.chunk_deadline = Clock::now() + s.options.max_chunk_duration;
  }
  s.chunk_start = std::min(s.chunk_start, log_time);
  s.chunk_end = std::max(s.chunk_end, log_time);
  s.chunk_index_entries[channel_id].emplace_back(log_time, s.chunk.size());
  detail::append_message(s.chunk, MessageHeader{channel_id, sequence, log_time, publish_time}, data);

  Statistics& st = s.stats;
  if (st.message_count == 0) {
    st.message_start_time = log_time;
    st.message_end_time = log_time;
  }
  st.message_start_time = std::min(st.message_start_time, log_time);
  st.message_end_time = std::max(st.message_end_time, log_time);
  ++st.message_count;
  ++st.channel_message_counts[channel_id];

  const bool due = s.options.max_chunk_duration.count() > 0 && Clock::now() >= s.chunk_deadline;
  if (s.chunk.size() >= s.options.chunk_size || due) {
    s.close_chunk();
  } else if (opened) {
    lock.unlock();
    s.wake.notify_all();
  }
}

void Writer::add_metadata(const Metadata& metadata) {
  std::lock_guard lock(impl_->mutex);
  impl_->rethrow_background_error();
  if (impl_->closed) throw std::logic_error("mcap writer: add_metadata after close");
  Bytes out;
  detail::append_metadata(out, metadata);
  impl_->metadata_indexes.push_back({impl_->offset, out.size(), metadata.name});
  impl_->write_all(out);
  ++impl_->stats.metadata_count;
}

void Writer::add_attachment(const Attachment& a) {
  std::lock_guard lock(impl_->mutex);
  impl_->rethrow_background_error();
  if (impl_->closed) throw std::logic_error("mcap writer: add_attachment after close");
  Bytes out;
  detail::append_attachment(out, a);
  impl_->attachment_indexes.push_back(
      {impl_->offset, out.size(), a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
  impl_->write_all(out);
  ++impl_->stats.attachment_count;
}

void Writer::flush() {
  std::lock_guard lock(impl_->mutex);
  impl_->rethrow_background_error();
  if (impl_->closed) return;
  impl_->close_chunk();
}

void Writer::close() {
  impl_->stop_flusher();
  std::lock_guard lock(impl_->mutex);
  if (impl_->closed) return;
  impl_->closed = true;
  struct FdCloser {
    int& fd;
    ~FdCloser() {
      ::close(fd);
      fd = -1;
    }
  } closer{impl_->fd};
  impl_->rethrow_background_error();
  impl_->finish();
}

std::uint64_t Writer::bytes_written() const {
  std::lock_guard lock(impl_->mutex);
  const Impl& s = *impl_;
  if (s.chunk.empty()) return s.offset;
  // Chunk record overhead, and the message indexes: 16 bytes per message plus 15 per channel.
  std::uint64_t index_bytes = 0;
  for (const auto& [channel, entries] : s.chunk_index_entries) index_bytes += 15 + 16 * entries.size();
  return s.offset + 64 + s.chunk.size() + index_bytes;
}

Statistics Writer::statistics() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

const std::string& Writer::path() const { return impl_->path; }

}  // namespace ntvarm::mcap
