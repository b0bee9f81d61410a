#include "ntvarm/mcap/reader.hpp"

#include <algorithm>
#include <cstdio>
#include <queue>
#include <set>
#include <stdexcept>

#include "byte_source.hpp"
#include "ntvarm/mcap/compression.hpp"
#include "ntvarm/mcap/crc32.hpp"
#include "ntvarm/mcap/info.hpp"
#include "record_io.hpp"

namespace ntvarm::mcap {

using detail::FormatError;

namespace {

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

std::string at(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

// Largest decompression ratio a valid stream can reach: an LZ4 sequence expands at most ~255x; a zstd RLE
// block stores up to 128 KiB in 4 bytes. A chunk claiming more cannot be valid, so nothing is allocated for
// it.
std::uint64_t max_expansion(Compression c, std::uint64_t compressed) {
  constexpr std::uint64_t kSlack = 1 << 16;
  switch (c) {
    case Compression::kLz4:
      return compressed > (~0ull - kSlack) / 256 ? ~0ull : compressed * 256 + kSlack;
    case Compression::kZstd:
      return compressed > (~0ull - kSlack) / 32768 ? ~0ull : compressed * 32768 + kSlack;
    case Compression::kNone:
      break;
  }
  return compressed;
}

struct LooseMessage {
  std::uint64_t offset;  // of the record
  std::uint64_t length;  // whole record
  Timestamp log_time;
};

}  // namespace

struct Reader::Impl {
  std::unique_ptr<detail::ByteSource> src;
  ReaderOptions options;
  std::uint64_t size = 0;
  std::uint64_t data_start = 0;
  std::uint32_t header_crc = crc32_init();           // running CRC of [0, data_start)
  std::uint32_t header_crc_no_magic = crc32_init();  // of [8, data_start)

  Header header;
  bool indexed = false;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  Statistics stats;
  std::vector<ChunkIndex> chunks;
  std::vector<LooseMessage> loose;
  std::vector<MetadataIndex> metadata_indexes;
  std::map<std::uint64_t, std::uint64_t> walked_metadata;  // offset -> record length, indexed reads only
  std::vector<AttachmentIndex> attachment_indexes;

  std::vector<Issue> issues;
  std::set<std::pair<std::uint64_t, std::string>> seen_issues;

  void issue(std::uint64_t offset, std::string message) {
    if (seen_issues.emplace(offset, message).second) issues.push_back({offset, std::move(message)});
  }

  // ---- opening ----

  void open() {
    size = src->size();
    if (size < kMagic.size()) {
      throw std::runtime_error("not an MCAP file: " + std::to_string(size) +
                               " bytes, shorter than the magic");
    }
    const Bytes magic = src->read(0, kMagic.size());
    if (!std::equal(magic.begin(), magic.end(), kMagic.begin())) {
      if (std::equal(magic.begin(), magic.begin() + 5, kMagic.begin())) {
        throw std::runtime_error("unsupported MCAP major version byte " + std::to_string(magic[5]));
      }
      throw std::runtime_error("not an MCAP file: the file does not start with the MCAP magic");
    }
    header_crc = crc32_update(header_crc, magic);
    data_start = kMagic.size();
    if (!read_header()) return;
    if (!options.force_scan && load_summary()) {
      indexed = true;
      return;
    }
    scan();
  }

  bool read_header() {
    const std::uint64_t pos = kMagic.size();
    if (size - pos < kRecordPrefixSize) {
      issue(pos, "file truncated inside the Header record (" + std::to_string(size) + " bytes in all)");
      data_start = size;
      return false;
    }
    const Bytes prefix = src->read(pos, kRecordPrefixSize);
    const std::uint64_t len = detail::load_u64(prefix.data() + 1);
    if (prefix[0] != static_cast<std::uint8_t>(Opcode::kHeader)) {
      issue(pos, std::string("the first record is ") + detail::opcode_name(prefix[0]) + ", not a Header");
      return true;  // scan the rest anyway
    }
    if (len > size - pos - kRecordPrefixSize) {
      issue(pos, "file truncated inside the Header record (it claims " + std::to_string(len) + " bytes)");
      data_start = size;
      return false;
    }
    const Bytes content = src->read(pos + kRecordPrefixSize, len);
    try {
      header = detail::parse_header(content);
    } catch (const FormatError& e) {
      issue(pos, e.what());
    }
    header_crc = crc32_update(crc32_update(header_crc, prefix), content);
    header_crc_no_magic = crc32_update(crc32_update(header_crc_no_magic, prefix), content);
    data_start = pos + kRecordPrefixSize + len;
    return true;
  }

  bool load_summary() {
    const std::uint64_t tail_size = kRecordPrefixSize + kFooterContentSize + kMagic.size();
    const std::string fallback = "; reading by a linear scan of the data section";
    if (size < data_start + tail_size) {
      issue(size, "no footer: the file was not closed (writer killed?) or is truncated" + fallback);
      return false;
    }
    const std::uint64_t footer_offset = size - tail_size;
    const Bytes tail = src->read(footer_offset, tail_size);
    if (!std::equal(kMagic.begin(), kMagic.end(), tail.end() - kMagic.size())) {
      issue(size,
            "no footer: the file does not end with the MCAP magic, it was not closed (writer killed?) or "
            "is truncated" +
                fallback);
      return false;
    }
    if (tail[0] != static_cast<std::uint8_t>(Opcode::kFooter) ||
        detail::load_u64(tail.data() + 1) != kFooterContentSize) {
      issue(footer_offset, "malformed footer record before the trailing magic" + fallback);
      return false;
    }
    const Footer footer = detail::parse_footer(
        std::span<const std::uint8_t>(tail).subspan(kRecordPrefixSize, kFooterContentSize));
    if (footer.summary_start == 0) return false;  // a valid file without summary
    if (footer.summary_start < data_start || footer.summary_start > footer_offset) {
      issue(footer_offset, "footer points the summary to offset " + std::to_string(footer.summary_start) +
                               ", outside the file's summary area" + fallback);
      return false;
    }
    if (footer.summary_offset_start != 0 &&
        (footer.summary_offset_start < footer.summary_start || footer.summary_offset_start > footer_offset)) {
      issue(footer_offset, "footer's summary offset start " + std::to_string(footer.summary_offset_start) +
                               " is outside the summary" + fallback);
      return false;
    }
    const Bytes summary = src->read(footer.summary_start, footer_offset - footer.summary_start);
    if (footer.summary_crc != 0 && options.verify_crcs) {
      std::uint32_t crc = crc32_update(crc32_init(), summary);
      crc = crc32_update(crc, std::span<const std::uint8_t>(tail).first(kRecordPrefixSize + 16));
      if (crc32_final(crc) != footer.summary_crc) {
        issue(footer.summary_start, "summary CRC mismatch (stored " + hex32(footer.summary_crc) +
                                        ", computed " + hex32(crc32_final(crc)) + ")" + fallback);
        return false;
      }
    }

    std::map<std::uint16_t, Schema> s_schemas;
    std::map<std::uint16_t, Channel> s_channels;
    std::vector<ChunkIndex> s_chunks;
    std::vector<MetadataIndex> s_meta;
    std::vector<AttachmentIndex> s_att;
    std::optional<Statistics> s_stats;
    try {
      detail::RecordCursor cursor(summary, "summary section");
      std::uint8_t op = 0;
      std::span<const std::uint8_t> content;
      std::uint64_t rel = 0;
      while (cursor.next(op, content, rel)) {
        switch (static_cast<Opcode>(op)) {
          case Opcode::kSchema: {
            Schema s = detail::parse_schema(content);
            if (s.id != 0) s_schemas[s.id] = std::move(s);
            break;
          }
          case Opcode::kChannel: {
            Channel c = detail::parse_channel(content);
            s_channels[c.id] = std::move(c);
            break;
          }
          case Opcode::kChunkIndex:
            s_chunks.push_back(detail::parse_chunk_index(content));
            break;
          case Opcode::kMetadataIndex:
            s_meta.push_back(detail::parse_metadata_index(content));
            break;
          case Opcode::kAttachmentIndex:
            s_att.push_back(detail::parse_attachment_index(content));
            break;
          case Opcode::kStatistics:
            s_stats = detail::parse_statistics(content);
            break;
          case Opcode::kSummaryOffset:
            break;
          case Opcode::kHeader:
          case Opcode::kFooter:
          case Opcode::kMessage:
          case Opcode::kChunk:
          case Opcode::kMessageIndex:
          case Opcode::kAttachment:
          case Opcode::kMetadata:
          case Opcode::kDataEnd:
            throw FormatError(std::string(detail::opcode_name(op)) + " record" +
                              at(footer.summary_start + rel) + " is not allowed in the summary section");
          default:
            break;  // unknown records are skipped, as the spec requires
        }
      }
    } catch (const FormatError& e) {
      issue(footer.summary_start, std::string("malformed summary: ") + e.what() + fallback);
      return false;
    }
    const std::uint64_t data_end = footer.summary_start;
    auto inside = [&](std::uint64_t off, std::uint64_t len) {
      return off >= data_start && len >= kRecordPrefixSize && off <= data_end && len <= data_end - off;
    };
    for (const auto& c : s_chunks) {
      if (!inside(c.chunk_start_offset, c.chunk_length)) {
        issue(c.chunk_start_offset, "summary has a chunk index outside the data section (offset " +
                                        std::to_string(c.chunk_start_offset) + ", length " +
                                        std::to_string(c.chunk_length) + ")" + fallback);
        return false;
      }
    }
    for (const auto& m : s_meta) {
      if (inside(m.offset, m.length))
        metadata_indexes.push_back(m);
      else
        issue(m.offset, "metadata index points outside the data section; ignored");
    }
    for (const auto& a : s_att) {
      if (inside(a.offset, a.length))
        attachment_indexes.push_back(a);
      else
        issue(a.offset, "attachment index points outside the data section; ignored");
    }
    std::sort(s_chunks.begin(), s_chunks.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
      return a.chunk_start_offset < b.chunk_start_offset;
    });
    schemas = std::move(s_schemas);
    channels = std::move(s_channels);
    chunks = std::move(s_chunks);
    index_loose_messages(data_end);
    if (s_stats) {
      stats = *s_stats;
    } else {
      stats.schema_count = static_cast<std::uint16_t>(schemas.size());
      stats.channel_count = static_cast<std::uint32_t>(channels.size());
      stats.chunk_count = static_cast<std::uint32_t>(chunks.size());
      stats.metadata_count = static_cast<std::uint32_t>(metadata_indexes.size());
      stats.attachment_count = static_cast<std::uint32_t>(attachment_indexes.size());
      for (const auto& m : loose) {
        if (stats.message_count++ == 0 || m.log_time < stats.message_start_time) {
          stats.message_start_time = m.log_time;
        }
        stats.message_end_time = std::max(stats.message_end_time, m.log_time);
      }
      for (const auto& c : chunks) {
        if (&c == &chunks.front() || c.message_start_time < stats.message_start_time) {
          stats.message_start_time = c.message_start_time;
        }
        stats.message_end_time = std::max(stats.message_end_time, c.message_end_time);
      }
    }
    return true;
  }

  // The summary indexes chunks only: a file may also hold messages outside chunks (an unchunked writer's, or
  // a mix). Walk the data section's top-level records by their prefixes (one small read per record, skipping
  // each chunk's body) to find them; a length that runs past the data section ends the walk with an issue.
  void index_loose_messages(std::uint64_t data_end) {
    constexpr std::uint64_t kMessageHeaderBytes = 2 + 4 + 8 + 8;  // channel, sequence, log and publish time
    std::uint64_t pos = data_start;
    while (pos < data_end && data_end - pos >= kRecordPrefixSize) {
      const Bytes prefix = src->read(pos, kRecordPrefixSize);
      const std::uint8_t op = prefix[0];
      const std::uint64_t len = detail::load_u64(prefix.data() + 1);
      if (op == 0 || len > data_end - pos - kRecordPrefixSize) {
        issue(pos, std::string(detail::opcode_name(op)) + " record" + at(pos) +
                       " runs past the data section; messages outside chunks after it are not indexed");
        return;
      }
      if (static_cast<Opcode>(op) == Opcode::kDataEnd) break;
      if (static_cast<Opcode>(op) == Opcode::kMessage && len >= kMessageHeaderBytes) {
        const Bytes head = src->read(pos + kRecordPrefixSize, kMessageHeaderBytes);
        loose.push_back({pos, kRecordPrefixSize + len, detail::load_u64(head.data() + 6)});
      } else if (static_cast<Opcode>(op) == Opcode::kMetadata) {
        walked_metadata.emplace(pos, kRecordPrefixSize + len);
      }
      pos += kRecordPrefixSize + len;
    }
    check_metadata_index();
  }

  // A metadata index that does not point at a Metadata record of the data section (seen in files of a
  // reference writer) would lose the record: the walk above found them all, so those are used instead.
  void check_metadata_index() {
    bool matches = metadata_indexes.size() == walked_metadata.size();
    for (const auto& m : metadata_indexes) {
      const auto it = walked_metadata.find(m.offset);
      matches = matches && it != walked_metadata.end() && it->second == m.length;
    }
    if (matches) return;
    issue(metadata_indexes.empty() ? data_start : metadata_indexes.front().offset,
          "the summary's metadata index (" + std::to_string(metadata_indexes.size()) +
              " entries) does not match the " + std::to_string(walked_metadata.size()) +
              " Metadata records of the data section; using those records");
    metadata_indexes.clear();
    for (const auto& [offset, length] : walked_metadata) {
      const Bytes content = src->read(offset + kRecordPrefixSize, length - kRecordPrefixSize);
      try {
        metadata_indexes.push_back({offset, length, detail::parse_metadata(content).name});
      } catch (const FormatError& e) {
        issue(offset, std::string("metadata record") + at(offset) + ": " + e.what());
      }
    }
  }

  // ---- linear scan ----

  void add_schema(std::uint64_t offset, Schema s) {
    if (s.id == 0) return;  // invalid by the spec; readers ignore it
    auto [it, added] = schemas.emplace(s.id, s);
    if (!added &&
        (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data)) {
      issue(offset,
            "schema " + std::to_string(s.id) + " redefined differently; keeping the first definition");
    }
  }

  void add_channel(std::uint64_t offset, Channel c) {
    auto [it, added] = channels.emplace(c.id, c);
    if (!added && (it->second.topic != c.topic || it->second.schema_id != c.schema_id ||
                   it->second.message_encoding != c.message_encoding || it->second.metadata != c.metadata)) {
      issue(offset,
            "channel " + std::to_string(c.id) + " redefined differently; keeping the first definition");
    }
  }

  void count_message(const MessageHeader& h) {
    if (stats.message_count == 0) stats.message_start_time = stats.message_end_time = h.log_time;
    stats.message_start_time = std::min(stats.message_start_time, h.log_time);
    stats.message_end_time = std::max(stats.message_end_time, h.log_time);
    ++stats.message_count;
    ++stats.channel_message_counts[h.channel_id];
  }

  // Finds the next offset >= from that starts a plausible Chunk, Schema or Channel record (used after
  // damage).
  std::optional<std::uint64_t> resync(std::uint64_t from) {
    constexpr std::uint64_t kWindow = 1 << 16;
    constexpr std::uint64_t kMaxDefinition = 1 << 20;
    for (std::uint64_t q = from; q < size && size - q >= kRecordPrefixSize;) {
      const Bytes w = src->read(q, std::min<std::uint64_t>(kWindow, size - q));
      for (std::size_t i = 0; i + kRecordPrefixSize <= w.size(); ++i) {
        const std::uint8_t op = w[i];
        if (op != 0x03 && op != 0x04 && op != 0x06) continue;
        const std::uint64_t pos = q + i;
        const std::uint64_t len = detail::load_u64(w.data() + i + 1);
        if (len > size - pos - kRecordPrefixSize) continue;
        if (op == 0x06) {
          // Chunk: the fixed fields, a known compression name and a records length that fills the record.
          constexpr std::uint64_t kFixed = 8 + 8 + 8 + 4 + 4;
          if (len < kFixed + 8) continue;
          const Bytes head = src->read(pos + kRecordPrefixSize, kFixed);
          const std::uint32_t name_len =
              detail::ByteReader(std::span<const std::uint8_t>(head).subspan(28), "Chunk").u32();
          if (name_len > 16 || kFixed + name_len + 8 > len) continue;
          const Bytes rest = src->read(pos + kRecordPrefixSize + kFixed, name_len + 8);
          const std::string name(rest.begin(), rest.begin() + name_len);
          if (!parse_compression(name)) continue;
          if (kFixed + name_len + 8 + detail::load_u64(rest.data() + name_len) != len) continue;
          return pos;
        }
        if (len > kMaxDefinition || len < 8) continue;
        const Bytes content = src->read(pos + kRecordPrefixSize, len);
        try {
          if (op == 0x03) {
            detail::ByteReader r(content, "Schema");
            if (r.u16() == 0) continue;
            r.str();
            r.str();
            r.bytes32();
            if (r.done()) return pos;
          } else {
            detail::ByteReader r(content, "Channel");
            r.u16();
            r.u16();
            r.str();
            r.str();
            r.string_map();
            if (r.done()) return pos;
          }
        } catch (const FormatError&) {
        }
      }
      if (w.size() <= kRecordPrefixSize) break;
      q += w.size() - (kRecordPrefixSize - 1);
    }
    return std::nullopt;
  }

  void scan() {
    std::uint64_t pos = data_start;
    std::uint32_t crc = header_crc;
    std::uint32_t crc_no_magic = header_crc_no_magic;
    bool crc_valid = true;
    bool saw_data_end = false;
    while (pos < size) {
      if (size - pos < kRecordPrefixSize) {
        issue(pos, "file truncated: " + std::to_string(size - pos) + " stray bytes" + at(pos) +
                       " (less than a record prefix)");
        break;
      }
      const Bytes prefix = src->read(pos, kRecordPrefixSize);
      const std::uint8_t op = prefix[0];
      const std::uint64_t len = detail::load_u64(prefix.data() + 1);
      if (op == 0 || len > size - pos - kRecordPrefixSize) {
        issue(pos, op == 0 ? "invalid record opcode 0" + at(pos) + " (corrupted data)"
                           : std::string(detail::opcode_name(op)) + " record" + at(pos) + " claims " +
                                 std::to_string(len) + " bytes but only " +
                                 std::to_string(size - pos - kRecordPrefixSize) +
                                 " remain: the file is truncated or the length is corrupted");
        const auto next = resync(pos + 1);
        if (!next) break;
        issue(*next,
              "resumed reading at the next intact-looking record" + at(*next) + " after damage" + at(pos));
        pos = *next;
        crc_valid = false;
        continue;
      }
      const Bytes content = src->read(pos + kRecordPrefixSize, len);
      try {
        switch (static_cast<Opcode>(op)) {
          case Opcode::kSchema:
            add_schema(pos, detail::parse_schema(content));
            break;
          case Opcode::kChannel:
            add_channel(pos, detail::parse_channel(content));
            break;
          case Opcode::kMessage: {
            const auto m = detail::parse_message(content);
            loose.push_back({pos, kRecordPrefixSize + len, m.header.log_time});
            count_message(m.header);
            break;
          }
          case Opcode::kChunk:
            scan_chunk(pos, len, content);
            break;
          case Opcode::kAttachment: {
            const auto a = detail::parse_attachment(content);
            if (a.stored_crc != 0 && options.verify_crcs && a.stored_crc != a.computed_crc) {
              issue(pos, "attachment '" + a.attachment.name + "'" + at(pos) + ": CRC mismatch; skipped");
              break;
            }
            attachment_indexes.push_back({pos, kRecordPrefixSize + len, a.attachment.log_time,
                                          a.attachment.create_time, a.attachment.data.size(),
                                          a.attachment.name, a.attachment.media_type});
            ++stats.attachment_count;
            break;
          }
          case Opcode::kMetadata: {
            const auto m = detail::parse_metadata(content);
            metadata_indexes.push_back({pos, kRecordPrefixSize + len, m.name});
            ++stats.metadata_count;
            break;
          }
          case Opcode::kDataEnd: {
            const std::uint32_t stored = detail::parse_data_end(content);
            // Writers differ on whether the leading magic is covered; accept either.
            const std::uint32_t from_start = crc32_final(crc);
            if (stored != 0 && crc_valid && options.verify_crcs && stored != from_start &&
                stored != crc32_final(crc_no_magic)) {
              issue(pos, "data section CRC mismatch (stored " + hex32(stored) + ", computed " +
                             hex32(from_start) + ")");
            }
            saw_data_end = true;
            break;
          }
          case Opcode::kHeader:
            issue(pos, "a second Header record" + at(pos) + "; ignored");
            break;
          case Opcode::kFooter:
            saw_data_end = true;
            break;
          default:
            break;  // index and summary records, unknown records: nothing to collect
        }
      } catch (const FormatError& e) {
        issue(pos, std::string(detail::opcode_name(op)) + " record" + at(pos) + " is malformed: " + e.what());
      }
      if (saw_data_end) break;
      crc = crc32_update(crc32_update(crc, prefix), content);
      crc_no_magic = crc32_update(crc32_update(crc_no_magic, prefix), content);
      pos += kRecordPrefixSize + len;
    }
    if (!saw_data_end && pos >= size)
      issue(size, "the data section has no Data End record (file not closed)");
    stats.schema_count = static_cast<std::uint16_t>(schemas.size());
    stats.channel_count = static_cast<std::uint32_t>(channels.size());
    stats.chunk_count = static_cast<std::uint32_t>(chunks.size());
  }

  void scan_chunk(std::uint64_t pos, std::uint64_t len, std::span<const std::uint8_t> content) {
    const detail::ChunkRecord c = detail::parse_chunk(content);
    ChunkIndex ci;
    ci.chunk_start_offset = pos;
    ci.chunk_length = kRecordPrefixSize + len;
    ci.compression = c.compression;
    ci.compressed_size = c.records.size();
    ci.uncompressed_size = c.uncompressed_size;
    ci.message_start_time = c.message_start_time;
    ci.message_end_time = c.message_end_time;
    const auto records = decode_chunk(pos, c);
    if (!records) return;
    bool any = false;
    Timestamp lo = 0, hi = 0;
    try {
      detail::RecordCursor cursor(*records, "chunk records");
      std::uint8_t op = 0;
      std::span<const std::uint8_t> rec;
      std::uint64_t rel = 0;
      while (cursor.next(op, rec, rel)) {
        if (op == static_cast<std::uint8_t>(Opcode::kSchema)) add_schema(pos, detail::parse_schema(rec));
        if (op == static_cast<std::uint8_t>(Opcode::kChannel)) add_channel(pos, detail::parse_channel(rec));
        if (op == static_cast<std::uint8_t>(Opcode::kMessage)) {
          const auto m = detail::parse_message(rec);
          lo = any ? std::min(lo, m.header.log_time) : m.header.log_time;
          hi = any ? std::max(hi, m.header.log_time) : m.header.log_time;
          any = true;
          count_message(m.header);
        }
      }
    } catch (const FormatError& e) {
      issue(pos, "chunk" + at(pos) + ": " + e.what() + "; the rest of the chunk is skipped");
    }
    // The times in the chunk header are outside its CRC: trust what the messages say.
    if (any) {
      ci.message_start_time = lo;
      ci.message_end_time = hi;
    }
    chunks.push_back(std::move(ci));
  }

  // Decompresses and verifies a chunk's records; reports and returns nullopt when the chunk is unusable.
  std::optional<Bytes> decode_chunk(std::uint64_t pos, const detail::ChunkRecord& c) {
    const auto comp = parse_compression(c.compression);
    if (!comp) {
      issue(pos, "chunk" + at(pos) + " uses unsupported compression '" + c.compression + "'; chunk skipped");
      return std::nullopt;
    }
    if (c.uncompressed_size > options.max_chunk_uncompressed_bytes ||
        c.uncompressed_size > max_expansion(*comp, c.records.size())) {
      issue(pos, "chunk" + at(pos) + " claims an implausible uncompressed size of " +
                     std::to_string(c.uncompressed_size) + " bytes (from " +
                     std::to_string(c.records.size()) + " stored bytes); chunk skipped");
      return std::nullopt;
    }
    Bytes out;
    try {
      out = decompress(*comp, c.records, c.uncompressed_size);
    } catch (const std::runtime_error& e) {
      issue(pos, "chunk" + at(pos) + ": " + e.what() + "; chunk skipped");
      return std::nullopt;
    }
    if (c.uncompressed_crc != 0 && options.verify_crcs) {
      const std::uint32_t computed = crc32(out);
      if (computed != c.uncompressed_crc) {
        issue(pos, "chunk" + at(pos) + ": CRC mismatch (stored " + hex32(c.uncompressed_crc) + ", computed " +
                       hex32(computed) + "); chunk skipped");
        return std::nullopt;
      }
    }
    return out;
  }

  // Reads a chunk the index points to (bounds were checked when the index was accepted).
  std::optional<Bytes> load_chunk(const ChunkIndex& ci) {
    const Bytes record = src->read(ci.chunk_start_offset, ci.chunk_length);
    const std::uint64_t len = detail::load_u64(record.data() + 1);
    if (record[0] != static_cast<std::uint8_t>(Opcode::kChunk) ||
        len != ci.chunk_length - kRecordPrefixSize) {
      issue(ci.chunk_start_offset, "chunk index points to a " + std::string(detail::opcode_name(record[0])) +
                                       " record of " + std::to_string(len) + " bytes" +
                                       at(ci.chunk_start_offset) + ", not to its chunk; chunk skipped");
      return std::nullopt;
    }
    try {
      const auto c = detail::parse_chunk(std::span<const std::uint8_t>(record).subspan(kRecordPrefixSize));
      return decode_chunk(ci.chunk_start_offset, c);
    } catch (const FormatError& e) {
      issue(ci.chunk_start_offset, "chunk" + at(ci.chunk_start_offset) + " is malformed: " + e.what());
      return std::nullopt;
    }
  }

  // ---- iteration ----

  struct Pending {
    Timestamp log_time;
    std::uint64_t block_offset;
    std::uint64_t record_offset;
    MessageHeader header;
    std::span<const std::uint8_t> data;
    std::shared_ptr<const Bytes> owner;
    bool operator>(const Pending& o) const {
      if (log_time != o.log_time) return log_time > o.log_time;
      if (block_offset != o.block_offset) return block_offset > o.block_offset;
      return record_offset > o.record_offset;
    }
  };

  struct Block {
    std::uint64_t offset;
    Timestamp start, end;
    bool is_chunk;
    std::size_t index;
  };

  // Loads a block and hands every message passing the filter to `sink` in file order.
  template <typename Sink>
  void load_block(const Block& b, const ReadFilter& f, const std::set<std::uint16_t>* wanted, Sink&& sink) {
    std::shared_ptr<const Bytes> buffer;
    if (b.is_chunk) {
      auto bytes = load_chunk(chunks[b.index]);
      if (!bytes) return;
      buffer = std::make_shared<const Bytes>(std::move(*bytes));
    } else {
      const LooseMessage& m = loose[b.index];
      buffer = std::make_shared<const Bytes>(src->read(m.offset, m.length));
    }
    try {
      detail::RecordCursor cursor(*buffer, b.is_chunk ? "chunk records" : "message");
      std::uint8_t op = 0;
      std::span<const std::uint8_t> rec;
      std::uint64_t rel = 0;
      while (cursor.next(op, rec, rel)) {
        if (op != static_cast<std::uint8_t>(Opcode::kMessage)) continue;
        const auto m = detail::parse_message(rec);
        if (f.start_time && m.header.log_time < *f.start_time) continue;
        if (f.end_time && m.header.log_time >= *f.end_time) continue;
        if (wanted && !wanted->count(m.header.channel_id)) continue;
        if (!channels.count(m.header.channel_id)) {
          issue(b.offset, "message on undefined channel " + std::to_string(m.header.channel_id) + " in the " +
                              (b.is_chunk ? "chunk" : "record") + at(b.offset) + "; skipped");
          continue;
        }
        sink(Pending{m.header.log_time, b.offset, rel, m.header, m.data, buffer});
      }
    } catch (const FormatError& e) {
      issue(b.offset, (b.is_chunk ? "chunk" : "message") + at(b.offset) + ": " + e.what() +
                          "; the rest of it is skipped");
    }
  }

  void emit(const Pending& p, const std::function<void(const MessageView&)>& cb) {
    const Channel& ch = channels.at(p.header.channel_id);
    const Schema* schema = nullptr;
    if (ch.schema_id != 0) {
      auto it = schemas.find(ch.schema_id);
      if (it != schemas.end())
        schema = &it->second;
      else
        issue(0, "channel '" + ch.topic + "' refers to undefined schema " + std::to_string(ch.schema_id));
    }
    cb(MessageView{ch, schema, p.header, p.data});
  }

  void for_each(const ReadFilter& f, ReadOrder order, const std::function<void(const MessageView&)>& cb) {
    std::set<std::uint16_t> wanted;
    for (const auto& [id, ch] : channels) {
      if (std::find(f.topics.begin(), f.topics.end(), ch.topic) != f.topics.end()) wanted.insert(id);
    }
    const std::set<std::uint16_t>* wanted_ptr = f.topics.empty() ? nullptr : &wanted;
    auto overlaps = [&](Timestamp s, Timestamp e) {
      return !(f.start_time && e < *f.start_time) && !(f.end_time && s >= *f.end_time);
    };

    std::vector<Block> blocks;
    for (std::size_t i = 0; i < chunks.size(); ++i) {
      const ChunkIndex& c = chunks[i];
      if (!overlaps(c.message_start_time, c.message_end_time)) continue;
      if (wanted_ptr && !c.message_index_offsets.empty() &&
          std::none_of(c.message_index_offsets.begin(), c.message_index_offsets.end(),
                       [&](const auto& kv) { return wanted.count(kv.first) > 0; })) {
        continue;
      }
      blocks.push_back({c.chunk_start_offset, c.message_start_time, c.message_end_time, true, i});
    }
    for (std::size_t i = 0; i < loose.size(); ++i) {
      if (overlaps(loose[i].log_time, loose[i].log_time)) {
        blocks.push_back({loose[i].offset, loose[i].log_time, loose[i].log_time, false, i});
      }
    }

    if (order == ReadOrder::kFile) {
      std::sort(blocks.begin(), blocks.end(),
                [](const Block& a, const Block& b) { return a.offset < b.offset; });
      for (const Block& b : blocks) load_block(b, f, wanted_ptr, [&](const Pending& p) { emit(p, cb); });
      return;
    }

    // Log-time order: a k-way merge that loads a block only once no pending message can precede its start.
    std::sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) {
      return a.start != b.start ? a.start < b.start : a.offset < b.offset;
    });
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> heap;
    std::size_t next = 0;
    while (true) {
      while (next < blocks.size() && (heap.empty() || blocks[next].start <= heap.top().log_time)) {
        load_block(blocks[next++], f, wanted_ptr, [&](const Pending& p) { heap.push(p); });
      }
      if (heap.empty()) break;
      const Pending p = heap.top();
      heap.pop();
      emit(p, cb);
    }
  }

  std::optional<Bytes> read_indexed_record(std::uint64_t offset, std::uint64_t length, Opcode expected,
                                           const char* what) {
    if (offset > size || length > size - offset || length < kRecordPrefixSize) return std::nullopt;
    Bytes rec = src->read(offset, length);
    if (rec[0] != static_cast<std::uint8_t>(expected) ||
        detail::load_u64(rec.data() + 1) != length - kRecordPrefixSize) {
      issue(offset, std::string(what) + " index points to a " + detail::opcode_name(rec[0]) + " record" +
                        at(offset) + "; ignored");
      return std::nullopt;
    }
    rec.erase(rec.begin(), rec.begin() + kRecordPrefixSize);
    return rec;
  }
};

Reader::Reader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

Reader Reader::open(const std::string& path, ReaderOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->src = detail::open_file_source(path);
  impl->options = options;
  try {
    impl->open();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return Reader(std::move(impl));
}

Reader Reader::from_bytes(std::span<const std::uint8_t> bytes, ReaderOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->src = detail::make_memory_source(bytes);
  impl->options = options;
  impl->open();
  return Reader(std::move(impl));
}

const Header& Reader::header() const { return impl_->header; }
bool Reader::indexed() const { return impl_->indexed; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
const Statistics& Reader::statistics() const { return impl_->stats; }
const std::vector<ChunkIndex>& Reader::chunk_indexes() const { return impl_->chunks; }
const std::vector<Issue>& Reader::issues() const { return impl_->issues; }

void Reader::for_each_message(const ReadFilter& filter, ReadOrder order,
                              const std::function<void(const MessageView&)>& callback) {
  impl_->for_each(filter, order, callback);
}

std::vector<Message> Reader::read_messages(const ReadFilter& filter, ReadOrder order) {
  std::vector<Message> out;
  for_each_message(filter, order, [&](const MessageView& m) {
    out.push_back(Message{m.header, Bytes(m.data.begin(), m.data.end())});
  });
  return out;
}

std::vector<Metadata> Reader::metadata() {
  std::vector<Metadata> out;
  for (const auto& idx : impl_->metadata_indexes) {
    auto content = impl_->read_indexed_record(idx.offset, idx.length, Opcode::kMetadata, "metadata");
    if (!content) continue;
    try {
      out.push_back(detail::parse_metadata(*content));
    } catch (const FormatError& e) {
      impl_->issue(idx.offset, std::string("metadata record") + at(idx.offset) + ": " + e.what());
    }
  }
  return out;
}

std::vector<Attachment> Reader::attachments() {
  std::vector<Attachment> out;
  for (const auto& idx : impl_->attachment_indexes) {
    auto content = impl_->read_indexed_record(idx.offset, idx.length, Opcode::kAttachment, "attachment");
    if (!content) continue;
    try {
      auto a = detail::parse_attachment(*content);
      if (a.stored_crc != 0 && impl_->options.verify_crcs && a.stored_crc != a.computed_crc) {
        impl_->issue(idx.offset,
                     "attachment '" + a.attachment.name + "'" + at(idx.offset) + ": CRC mismatch; skipped");
        continue;
      }
      out.push_back(std::move(a.attachment));
    } catch (const FormatError& e) {
      impl_->issue(idx.offset, std::string("attachment record") + at(idx.offset) + ": " + e.what());
    }
  }
  return out;
}

FileInfo Reader::info() const {
  const Impl& s = *impl_;
  FileInfo fi;
  fi.header = s.header;
  fi.indexed = s.indexed;
  fi.message_count = s.stats.message_count;
  fi.start_time = s.stats.message_start_time;
  fi.end_time = s.stats.message_end_time;
  fi.chunk_count = s.chunks.size();
  fi.attachment_count = s.stats.attachment_count;
  fi.metadata_count = s.stats.metadata_count;
  for (const auto& [id, ch] : s.channels) {
    TopicInfo t;
    t.topic = ch.topic;
    t.channel_id = id;
    t.message_encoding = ch.message_encoding;
    if (auto it = s.schemas.find(ch.schema_id); it != s.schemas.end()) {
      t.schema_name = it->second.name;
      t.schema_encoding = it->second.encoding;
    }
    if (auto it = s.stats.channel_message_counts.find(id); it != s.stats.channel_message_counts.end()) {
      t.message_count = it->second;
    }
    fi.topics.push_back(std::move(t));
  }
  for (const auto& c : s.chunks) {
    CompressionInfo& ci = fi.compression[c.compression];
    ++ci.chunks;
    ci.compressed_bytes += c.compressed_size;
    ci.uncompressed_bytes += c.uncompressed_size;
  }
  fi.issues = s.issues;
  return fi;
}

}  // namespace ntvarm::mcap
