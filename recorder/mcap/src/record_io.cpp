#include "record_io.hpp"

#include "ntvarm/mcap/crc32.hpp"

namespace ntvarm::mcap::detail {

void append_header(Bytes& out, const Header& h) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kHeader);
  w.str(h.profile);
  w.str(h.library);
  w.end_record(at);
}

void append_footer(Bytes& out, const Footer& f) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kFooter);
  w.u64(f.summary_start);
  w.u64(f.summary_offset_start);
  w.u32(f.summary_crc);
  w.end_record(at);
}

void append_schema(Bytes& out, const Schema& s) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kSchema);
  w.u16(s.id);
  w.str(s.name);
  w.str(s.encoding);
  w.bytes32(s.data);
  w.end_record(at);
}

void append_channel(Bytes& out, const Channel& c) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kChannel);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.str(c.topic);
  w.str(c.message_encoding);
  w.string_map(c.metadata);
  w.end_record(at);
}

void append_message(Bytes& out, const MessageHeader& h, std::span<const std::uint8_t> data) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMessage);
  w.u16(h.channel_id);
  w.u32(h.sequence);
  w.u64(h.log_time);
  w.u64(h.publish_time);
  w.raw(data);
  w.end_record(at);
}

void append_chunk(Bytes& out, const ChunkRecord& c) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kChunk);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.uncompressed_size);
  w.u32(c.uncompressed_crc);
  w.str(c.compression);
  w.bytes64(c.records);
  w.end_record(at);
}

void append_message_index(Bytes& out, std::uint16_t channel_id, const IndexEntries& entries) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMessageIndex);
  w.u16(channel_id);
  const auto len = w.begin_length32();
  for (const auto& [t, off] : entries) {
    w.u64(t);
    w.u64(off);
  }
  w.end_length32(len);
  w.end_record(at);
}

void append_chunk_index(Bytes& out, const ChunkIndex& c) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kChunkIndex);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  w.id_u64_map(c.message_index_offsets);
  w.u64(c.message_index_length);
  w.str(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
  w.end_record(at);
}

void append_attachment(Bytes& out, const Attachment& a) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kAttachment);
  const std::size_t content_start = w.size();
  w.u64(a.log_time);
  w.u64(a.create_time);
  w.str(a.name);
  w.str(a.media_type);
  w.bytes64(a.data);
  // The CRC covers the preceding fields of the record content.
  w.u32(crc32(std::span<const std::uint8_t>(out).subspan(content_start, w.size() - content_start)));
  w.end_record(at);
}

void append_attachment_index(Bytes& out, const AttachmentIndex& a) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kAttachmentIndex);
  w.u64(a.offset);
  w.u64(a.length);
  w.u64(a.log_time);
  w.u64(a.create_time);
  w.u64(a.data_size);
  w.str(a.name);
  w.str(a.media_type);
  w.end_record(at);
}

void append_statistics(Bytes& out, const Statistics& s) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kStatistics);
  w.u64(s.message_count);
  w.u16(s.schema_count);
  w.u32(s.channel_count);
  w.u32(s.attachment_count);
  w.u32(s.metadata_count);
  w.u32(s.chunk_count);
  w.u64(s.message_start_time);
  w.u64(s.message_end_time);
  w.id_u64_map(s.channel_message_counts);
  w.end_record(at);
}

void append_metadata(Bytes& out, const Metadata& m) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMetadata);
  w.str(m.name);
  w.string_map(m.metadata);
  w.end_record(at);
}

void append_metadata_index(Bytes& out, const MetadataIndex& m) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMetadataIndex);
  w.u64(m.offset);
  w.u64(m.length);
  w.str(m.name);
  w.end_record(at);
}

void append_summary_offset(Bytes& out, const SummaryOffset& s) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kSummaryOffset);
  w.u8(static_cast<std::uint8_t>(s.group_opcode));
  w.u64(s.group_start);
  w.u64(s.group_length);
  w.end_record(at);
}

void append_data_end(Bytes& out, std::uint32_t data_section_crc) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kDataEnd);
  w.u32(data_section_crc);
  w.end_record(at);
}

Header parse_header(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Header");
  Header h;
  h.profile = r.str();
  h.library = r.str();
  return h;
}

Footer parse_footer(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Footer");
  Footer f;
  f.summary_start = r.u64();
  f.summary_offset_start = r.u64();
  f.summary_crc = r.u32();
  return f;
}

Schema parse_schema(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Schema");
  Schema s;
  s.id = r.u16();
  s.name = r.str();
  s.encoding = r.str();
  s.data = r.bytes32();
  return s;
}

Channel parse_channel(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Channel");
  Channel c;
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.str();
  c.message_encoding = r.str();
  c.metadata = r.string_map();
  return c;
}

ParsedMessage parse_message(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Message");
  ParsedMessage m;
  m.header.channel_id = r.u16();
  m.header.sequence = r.u32();
  m.header.log_time = r.u64();
  m.header.publish_time = r.u64();
  m.data = r.raw(r.remaining());
  return m;
}

ChunkRecord parse_chunk(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Chunk");
  ChunkRecord c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.uncompressed_size = r.u64();
  c.uncompressed_crc = r.u32();
  c.compression = r.str();
  c.records = r.bytes64();
  return c;
}

std::pair<std::uint16_t, IndexEntries> parse_message_index(std::span<const std::uint8_t> content) {
  ByteReader r(content, "MessageIndex");
  const std::uint16_t id = r.u16();
  ByteReader entries(r.raw(r.u32()), "MessageIndex entries");
  IndexEntries out;
  out.reserve(entries.remaining() / 16);
  while (!entries.done()) {
    const Timestamp t = entries.u64();
    out.emplace_back(t, entries.u64());
  }
  return {id, std::move(out)};
}

ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content) {
  ByteReader r(content, "ChunkIndex");
  ChunkIndex c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.chunk_start_offset = r.u64();
  c.chunk_length = r.u64();
  c.message_index_offsets = r.id_u64_map();
  c.message_index_length = r.u64();
  c.compression = r.str();
  c.compressed_size = r.u64();
  c.uncompressed_size = r.u64();
  return c;
}

ParsedAttachment parse_attachment(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Attachment");
  ParsedAttachment p;
  p.attachment.log_time = r.u64();
  p.attachment.create_time = r.u64();
  p.attachment.name = r.str();
  p.attachment.media_type = r.str();
  auto data = r.bytes64();
  p.attachment.data.assign(data.begin(), data.end());
  p.computed_crc = crc32(content.first(r.position()));
  p.stored_crc = r.u32();
  return p;
}

AttachmentIndex parse_attachment_index(std::span<const std::uint8_t> content) {
  ByteReader r(content, "AttachmentIndex");
  AttachmentIndex a;
  a.offset = r.u64();
  a.length = r.u64();
  a.log_time = r.u64();
  a.create_time = r.u64();
  a.data_size = r.u64();
  a.name = r.str();
  a.media_type = r.str();
  return a;
}

Statistics parse_statistics(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Statistics");
  Statistics s;
  s.message_count = r.u64();
  s.schema_count = r.u16();
  s.channel_count = r.u32();
  s.attachment_count = r.u32();
  s.metadata_count = r.u32();
  s.chunk_count = r.u32();
  s.message_start_time = r.u64();
  s.message_end_time = r.u64();
  s.channel_message_counts = r.id_u64_map();
  return s;
}

Metadata parse_metadata(std::span<const std::uint8_t> content) {
  ByteReader r(content, "Metadata");
  Metadata m;
  m.name = r.str();
  m.metadata = r.string_map();
  return m;
}

MetadataIndex parse_metadata_index(std::span<const std::uint8_t> content) {
  ByteReader r(content, "MetadataIndex");
  MetadataIndex m;
  m.offset = r.u64();
  m.length = r.u64();
  m.name = r.str();
  return m;
}

SummaryOffset parse_summary_offset(std::span<const std::uint8_t> content) {
  ByteReader r(content, "SummaryOffset");
  SummaryOffset s;
  s.group_opcode = static_cast<Opcode>(r.u8());
  s.group_start = r.u64();
  s.group_length = r.u64();
  return s;
}

std::uint32_t parse_data_end(std::span<const std::uint8_t> content) {
  ByteReader r(content, "DataEnd");
  return r.u32();
}

const char* opcode_name(std::uint8_t op) {
  switch (op) {
    case 0x01:
      return "Header";
    case 0x02:
      return "Footer";
    case 0x03:
      return "Schema";
    case 0x04:
      return "Channel";
    case 0x05:
      return "Message";
    case 0x06:
      return "Chunk";
    case 0x07:
      return "MessageIndex";
    case 0x08:
      return "ChunkIndex";
    case 0x09:
      return "Attachment";
    case 0x0A:
      return "AttachmentIndex";
    case 0x0B:
      return "Statistics";
    case 0x0C:
      return "Metadata";
    case 0x0D:
      return "MetadataIndex";
    case 0x0E:
      return "SummaryOffset";
    case 0x0F:
      return "DataEnd";
    default:
      return "unknown record";
  }
}

bool RecordCursor::next(std::uint8_t& opcode, std::span<const std::uint8_t>& content, std::uint64_t& offset) {
  if (pos_ == data_.size()) return false;
  const std::size_t left = data_.size() - pos_;
  if (left < kRecordPrefixSize) {
    throw FormatError(std::string(what_) + ": " + std::to_string(left) + " stray bytes at offset " +
                      std::to_string(pos_) + " (less than a record prefix)");
  }
  opcode = data_[pos_];
  const std::uint64_t len = load_u64(data_.data() + pos_ + 1);
  if (len > left - kRecordPrefixSize) {
    throw FormatError(std::string(what_) + ": " + opcode_name(opcode) + " record at offset " +
                      std::to_string(pos_) + " claims " + std::to_string(len) + " bytes but only " +
                      std::to_string(left - kRecordPrefixSize) + " remain");
  }
  offset = pos_;
  content = data_.subspan(pos_ + kRecordPrefixSize, static_cast<std::size_t>(len));
  pos_ += kRecordPrefixSize + static_cast<std::size_t>(len);
  return true;
}

}  // namespace ntvarm::mcap::detail
