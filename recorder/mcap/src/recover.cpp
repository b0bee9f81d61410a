#include "ntvarm/mcap/recover.hpp"

#include <map>

#include "ntvarm/mcap/writer.hpp"

namespace ntvarm::mcap {

RecoverReport recover(const std::string& input, const std::string& output, RecoverOptions options) {
  // A scan trusts nothing the summary says; it finds every intact chunk, even after a damaged one.
  ReaderOptions ro;
  ro.force_scan = true;
  Reader reader = Reader::open(input, ro);

  WriterOptions wo;
  wo.profile = reader.header().profile;
  wo.library = reader.header().library.empty() ? "ntvarm_mcap recover" : reader.header().library;
  wo.compression = options.compression;
  wo.chunk_size = options.chunk_size;
  wo.max_chunk_duration = std::chrono::milliseconds(0);
  wo.background_flush = false;
  wo.sync = options.sync ? SyncPolicy::kOnClose : SyncPolicy::kNone;
  Writer writer(output, wo);

  // The writer numbers schemas and channels itself; map the input's ids onto the new ones.
  std::map<std::uint16_t, std::uint16_t> schema_ids{{0, 0}};
  for (const auto& [id, s] : reader.schemas()) schema_ids[id] = writer.add_schema(s.name, s.encoding, s.data);
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  for (const auto& [id, c] : reader.channels()) {
    const auto it = schema_ids.find(c.schema_id);
    channel_ids[id] =
        writer.add_channel(c.topic, it == schema_ids.end() ? 0 : it->second, c.message_encoding, c.metadata);
  }

  RecoverReport report;
  reader.for_each_message({}, ReadOrder::kFile, [&](const MessageView& m) {
    writer.write(channel_ids.at(m.header.channel_id), m.header.sequence, m.header.log_time,
                 m.header.publish_time, m.data);
    ++report.messages;
  });
  for (const auto& md : reader.metadata()) writer.add_metadata(md);
  for (const auto& a : reader.attachments()) writer.add_attachment(a);
  writer.close();
  report.chunks = reader.chunk_indexes().size();
  report.issues = reader.issues();
  return report;
}

}  // namespace ntvarm::mcap
