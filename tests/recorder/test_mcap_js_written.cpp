// Our MCAP reader on files it did not write: the reference TypeScript writer (@mcap/core's McapWriter, run by
// write_mcap_js.mjs before this test) wrote every chunk compression, chunked and not, with a full summary and
// with none, and a JSON sidecar of what it wrote. Each file must read back exactly, both through the summary
// (when there is one) and by scanning the data section.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ntvarm/mcap/reader.hpp"

namespace {

namespace fs = std::filesystem;
using ntvarm::mcap::Reader;
using ntvarm::mcap::ReaderOptions;

std::string hex(const std::vector<std::uint8_t>& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (std::uint8_t b : bytes) {
    out.push_back(digits[b >> 4]);
    out.push_back(digits[b & 0xf]);
  }
  return out;
}

std::vector<fs::path> js_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(NTVARM_JS_MCAP_DIR)) {
    if (e.path().extension() == ".mcap") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void expect_same_as_written(Reader& reader, const nlohmann::json& want, const std::string& label,
                            bool known_metadata_index_defect = false) {
  ASSERT_EQ(reader.schemas().size(), want["schemas"].size()) << label;
  for (const auto& s : want["schemas"]) {
    const auto it = reader.schemas().find(s["id"].get<std::uint16_t>());
    ASSERT_NE(it, reader.schemas().end()) << label << ": schema " << s["id"];
    EXPECT_EQ(it->second.name, s["name"]) << label;
    EXPECT_EQ(it->second.encoding, s["encoding"]) << label;
    EXPECT_EQ(hex(it->second.data), s["data"]) << label;
  }
  ASSERT_EQ(reader.channels().size(), want["channels"].size()) << label;
  for (const auto& c : want["channels"]) {
    const auto it = reader.channels().find(c["id"].get<std::uint16_t>());
    ASSERT_NE(it, reader.channels().end()) << label << ": channel " << c["id"];
    EXPECT_EQ(it->second.topic, c["topic"]) << label;
    EXPECT_EQ(it->second.message_encoding, c["message_encoding"]) << label;
    EXPECT_EQ(it->second.schema_id, c["schema_id"].get<std::uint16_t>()) << label;
    EXPECT_EQ(nlohmann::json(it->second.metadata), c["metadata"]) << label;
  }

  // File order is write order: the writer appends messages as they come, whatever their log times.
  const auto messages = reader.read_messages({}, ntvarm::mcap::ReadOrder::kFile);
  ASSERT_EQ(messages.size(), want["messages"].size()) << label;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const auto& m = messages[i];
    const auto& w = want["messages"][i];
    ASSERT_EQ(m.header.channel_id, w["channel_id"].get<std::uint16_t>()) << label << " message " << i;
    ASSERT_EQ(m.header.sequence, w["sequence"].get<std::uint32_t>()) << label << " message " << i;
    ASSERT_EQ(std::to_string(m.header.log_time), w["log_time"]) << label << " message " << i;
    ASSERT_EQ(std::to_string(m.header.publish_time), w["publish_time"]) << label << " message " << i;
    ASSERT_EQ(hex(m.data), w["data"]) << label << " message " << i;
  }
  // Log-time order: the same messages, sorted stably by log time.
  const auto by_time = reader.read_messages({}, ntvarm::mcap::ReadOrder::kLogTime);
  ASSERT_EQ(by_time.size(), messages.size()) << label;
  EXPECT_TRUE(std::is_sorted(by_time.begin(), by_time.end(), [](const auto& a, const auto& b) {
    return a.header.log_time < b.header.log_time;
  })) << label;

  const auto metadata = reader.metadata();
  ASSERT_EQ(metadata.size(), want["metadata"].size()) << label;
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    EXPECT_EQ(metadata[i].name, want["metadata"][i]["name"]) << label;
    EXPECT_EQ(nlohmann::json(metadata[i].metadata), want["metadata"][i]["metadata"]) << label;
  }
  const auto attachments = reader.attachments();
  ASSERT_EQ(attachments.size(), want["attachments"].size()) << label;
  for (std::size_t i = 0; i < attachments.size(); ++i) {
    const auto& a = want["attachments"][i];
    EXPECT_EQ(attachments[i].name, a["name"]) << label;
    EXPECT_EQ(attachments[i].media_type, a["media_type"]) << label;
    EXPECT_EQ(std::to_string(attachments[i].log_time), a["log_time"]) << label;
    EXPECT_EQ(std::to_string(attachments[i].create_time), a["create_time"]) << label;
    EXPECT_EQ(hex(attachments[i].data), a["data"]) << label;
  }
  // Nothing the reads met may have been a problem either (issues are found lazily, record by record), but
  // for one known defect of the reference writer: unchunked, it indexes its Metadata record at the offset of
  // the first record after the Header. The reader must say so and still return the record (checked above).
  for (const auto& issue : reader.issues()) {
    if (known_metadata_index_defect && issue.message.find("metadata index") != std::string::npos) continue;
    ADD_FAILURE() << label << ": " << issue.offset << ": " << issue.message;
  }
}

TEST(McapWrittenByReferenceWriter, EveryVariantIsThere) {
  // 3 compressions chunked + unchunked, each with and without a summary (write_mcap_js.mjs).
  EXPECT_EQ(js_files().size(), 8u);
}

TEST(McapWrittenByReferenceWriter, ReadsBackExactlyThroughTheSummaryAndByScanning) {
  const auto files = js_files();
  ASSERT_FALSE(files.empty());
  for (const auto& file : files) {
    nlohmann::json want;
    std::ifstream(fs::path(file).replace_extension(".json")) >> want;
    SCOPED_TRACE(file.filename().string());

    Reader indexed = Reader::open(file.string());
    // A file with a summary must be read through it; one without is scanned.
    EXPECT_EQ(indexed.indexed(), want["summary"].get<bool>());
    const bool defect = want["summary"].get<bool>() && !want["chunked"].get<bool>();
    expect_same_as_written(indexed, want, "default read", defect);
    if (defect) {
      const auto& issues = indexed.issues();
      EXPECT_TRUE(std::any_of(issues.begin(), issues.end(), [](const auto& i) {
        return i.message.find("metadata index") != std::string::npos;
      })) << "the reference writer's wrong metadata index went unreported";
    }
    if (want["summary"].get<bool>()) {
      EXPECT_EQ(indexed.statistics().message_count, want["messages"].size());
      EXPECT_EQ(indexed.statistics().channel_count, want["channels"].size());
      if (want["chunked"].get<bool>()) {
        EXPECT_GT(indexed.statistics().chunk_count, 1u);
      }
    }

    ReaderOptions scan;
    scan.force_scan = true;
    Reader scanned = Reader::open(file.string(), scan);
    EXPECT_FALSE(scanned.indexed());
    expect_same_as_written(scanned, want, "scan");
  }
}

}  // namespace
