#include "ntvarm/mcap/recover.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "ntvarm/mcap/writer.hpp"

namespace ntvarm::mcap {
namespace {

namespace fs = std::filesystem;

// FNV-1a over the payload: with the channel, sequence, times and size it tells two copies of one message
// (read once through the summary, once by the scan) from two messages.
std::uint64_t fingerprint(std::span<const std::uint8_t> data) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::uint8_t b : data) h = (h ^ b) * 1099511628211ull;
  return h;
}

using MessageKey =
    std::tuple<std::uint16_t, std::uint32_t, std::uint64_t, std::uint64_t, std::size_t, std::uint64_t>;

MessageKey key_of(const MessageView& m) {
  return {m.header.channel_id,   m.header.sequence, m.header.log_time,
          m.header.publish_time, m.data.size(),     fingerprint(m.data)};
}

// equivalent() compares device and inode: the same file under another path, through a symlink or a hard
// link. Writing the output would truncate the input before it is read.
void refuse_same_file(const std::string& input, const std::string& output) {
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  const bool same = fs::equivalent(input, output, ec);
  if (ec)
    throw std::runtime_error("recover: cannot tell whether " + output + " is " + input + ": " + ec.message());
  if (same) {
    throw std::runtime_error("recover: the output " + output + " is the input file " + input +
                             " (writing it would destroy the input); choose another output");
  }
}

}  // namespace

RecoverReport recover(const std::string& input, const std::string& output, RecoverOptions options) {
  refuse_same_file(input, output);
  // A scan trusts nothing the summary says; it finds every intact chunk, even after a damaged one. The
  // reader the other verbs use (through the summary, when it is intact) may still know more: a schema or
  // channel whose only intact copy is in the summary section, a chunk the scan lost track of. The output
  // takes the union, so it is never worse than the input as the other verbs read it.
  ReaderOptions scan_options;
  scan_options.force_scan = true;
  Reader scan = Reader::open(input, scan_options);
  std::optional<Reader> indexed;
  try {
    indexed.emplace(Reader::open(input));
  } catch (const std::exception&) {
    // not readable through its summary either: the scan is all there is
  }

  // Schemas and channels: a summary that passed its checks (Reader::indexed) holds copies the footer's CRC
  // vouches for, where data-section records have none of their own; so its copies come first, and the scan
  // adds what the summary lacks (or everything, when there is no usable summary).
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  if (indexed && indexed->indexed()) {
    schemas = indexed->schemas();
    channels = indexed->channels();
  }
  for (const auto& [id, sc] : scan.schemas()) schemas.emplace(id, sc);
  for (const auto& [id, c] : scan.channels()) channels.emplace(id, c);
  if (indexed && !indexed->indexed()) {
    for (const auto& [id, sc] : indexed->schemas()) schemas.emplace(id, sc);
    for (const auto& [id, c] : indexed->channels()) channels.emplace(id, c);
  }

  WriterOptions wo;
  wo.profile = scan.header().profile;
  wo.library = scan.header().library.empty() ? "ntvarm_mcap recover" : scan.header().library;
  wo.compression = options.compression;
  wo.chunk_size = options.chunk_size;
  wo.max_chunk_duration = std::chrono::milliseconds(0);
  wo.background_flush = false;
  wo.sync = options.sync ? SyncPolicy::kOnClose : SyncPolicy::kNone;
  Writer writer(output, wo);

  // The writer numbers schemas and channels itself; map the input's ids onto the new ones.
  std::map<std::uint16_t, std::uint16_t> schema_ids{{0, 0}};
  for (const auto& [id, s] : schemas) schema_ids[id] = writer.add_schema(s.name, s.encoding, s.data);
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  for (const auto& [id, c] : channels) {
    const auto it = schema_ids.find(c.schema_id);
    channel_ids[id] =
        writer.add_channel(c.topic, it == schema_ids.end() ? 0 : it->second, c.message_encoding, c.metadata);
  }

  RecoverReport report;
  std::set<MessageKey> written;
  const auto copy = [&](const MessageView& m) {
    const auto channel = channel_ids.find(m.header.channel_id);
    if (channel == channel_ids.end()) return;  // a message of a channel neither reader knows
    if (!written.insert(key_of(m)).second) return;
    writer.write(channel->second, m.header.sequence, m.header.log_time, m.header.publish_time, m.data);
    ++report.messages;
  };
  scan.for_each_message({}, ReadOrder::kFile, copy);
  if (indexed) indexed->for_each_message({}, ReadOrder::kFile, copy);

  std::set<std::string> metadata_seen;
  const auto add_metadata = [&](Reader& r) {
    for (const auto& md : r.metadata()) {
      std::string key = md.name;
      for (const auto& [k, v] : md.metadata) key += '\0' + k + '\0' + v;
      if (metadata_seen.insert(key).second) writer.add_metadata(md);
    }
  };
  add_metadata(scan);
  if (indexed) add_metadata(*indexed);
  std::set<std::tuple<std::string, std::uint64_t, std::uint64_t, std::size_t>> attachments_seen;
  const auto add_attachments = [&](Reader& r) {
    for (const auto& a : r.attachments()) {
      if (attachments_seen.insert({a.name, a.log_time, fingerprint(a.data), a.data.size()}).second)
        writer.add_attachment(a);
    }
  };
  add_attachments(scan);
  if (indexed) add_attachments(*indexed);
  writer.close();
  report.chunks = scan.chunk_indexes().size();
  report.issues = scan.issues();
  return report;
}

}  // namespace ntvarm::mcap
