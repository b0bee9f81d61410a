#pragma once
// `recorder export FILE --csv DIR`: one CSV per topic (the topic name with '/' replaced by '_', + .csv),
// columns log_time_ns, publish_time_ns, sequence, then the message fields (message_fields.hpp); a sequence
// gets as many columns as its longest value in the file, shorter values leave the extra cells empty.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ntvarm::recorder {

struct ExportSummary {
  std::map<std::string, std::string> files;             // topic -> CSV path
  std::map<std::string, std::uint64_t> rows_per_topic;  // topic -> rows written
  std::vector<std::string> issues;                      // skipped channels/messages, damage in the file
};

// Throws std::runtime_error when the file cannot be opened or is not MCAP, or a CSV cannot be written.
ExportSummary export_csv(const std::string& input, const std::string& directory,
                         const std::string& topics_regex = "");

// CSV cell quoting (RFC 4180): quotes the text when it holds a comma, quote or line break; bytes that are
// not valid UTF-8 become U+FFFD.
std::string csv_cell(const std::string& text);

}  // namespace ntvarm::recorder
