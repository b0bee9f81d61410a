#pragma once
// Serialization and parsing of individual MCAP records (internal). append_* add a whole record (opcode and
// length included) to a buffer; parse_* take a record's content and throw FormatError when it is malformed.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "byte_io.hpp"
#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap::detail {

struct ChunkRecord {
  Timestamp message_start_time = 0;
  Timestamp message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::span<const std::uint8_t> records;  // compressed
};

struct ParsedMessage {
  MessageHeader header;
  std::span<const std::uint8_t> data;
};

struct ParsedAttachment {
  Attachment attachment;
  std::uint32_t stored_crc = 0;
  std::uint32_t computed_crc = 0;
};

using IndexEntries = std::vector<std::pair<Timestamp, std::uint64_t>>;

void append_header(Bytes& out, const Header& h);
void append_footer(Bytes& out, const Footer& f);
void append_schema(Bytes& out, const Schema& s);
void append_channel(Bytes& out, const Channel& c);
void append_message(Bytes& out, const MessageHeader& h, std::span<const std::uint8_t> data);
void append_chunk(Bytes& out, const ChunkRecord& c);
void append_message_index(Bytes& out, std::uint16_t channel_id, const IndexEntries& entries);
void append_chunk_index(Bytes& out, const ChunkIndex& c);
void append_attachment(Bytes& out, const Attachment& a);
void append_attachment_index(Bytes& out, const AttachmentIndex& a);
void append_statistics(Bytes& out, const Statistics& s);
void append_metadata(Bytes& out, const Metadata& m);
void append_metadata_index(Bytes& out, const MetadataIndex& m);
void append_summary_offset(Bytes& out, const SummaryOffset& s);
void append_data_end(Bytes& out, std::uint32_t data_section_crc);

Header parse_header(std::span<const std::uint8_t> content);
Footer parse_footer(std::span<const std::uint8_t> content);
Schema parse_schema(std::span<const std::uint8_t> content);
Channel parse_channel(std::span<const std::uint8_t> content);
ParsedMessage parse_message(std::span<const std::uint8_t> content);
ChunkRecord parse_chunk(std::span<const std::uint8_t> content);
std::pair<std::uint16_t, IndexEntries> parse_message_index(std::span<const std::uint8_t> content);
ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content);
ParsedAttachment parse_attachment(std::span<const std::uint8_t> content);
AttachmentIndex parse_attachment_index(std::span<const std::uint8_t> content);
Statistics parse_statistics(std::span<const std::uint8_t> content);
Metadata parse_metadata(std::span<const std::uint8_t> content);
MetadataIndex parse_metadata_index(std::span<const std::uint8_t> content);
SummaryOffset parse_summary_offset(std::span<const std::uint8_t> content);
std::uint32_t parse_data_end(std::span<const std::uint8_t> content);

const char* opcode_name(std::uint8_t op);

// Walks <opcode><length><content> records in a buffer. next() returns false at the end; throws FormatError
// when a record claims more bytes than the buffer holds.
class RecordCursor {
 public:
  RecordCursor(std::span<const std::uint8_t> data, const char* what) : data_(data), what_(what) {}
  bool next(std::uint8_t& opcode, std::span<const std::uint8_t>& content, std::uint64_t& offset);

 private:
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  const char* what_;
};

}  // namespace ntvarm::mcap::detail
