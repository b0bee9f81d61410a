#include "ntvarm/recorder/csv_export.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <stdexcept>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/recorder/message_fields.hpp"
#include "ntvarm/recorder/utf8.hpp"

namespace ntvarm::recorder {

namespace {

std::span<const std::byte> as_bytes(std::span<const std::uint8_t> s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

std::string file_name(const std::string& topic) {
  std::string name = topic;
  for (char& c : name) {
    if (c == '/' || c == '\\' || c == ':' || c == ' ') c = '_';
  }
  while (!name.empty() && name.front() == '_') name.erase(name.begin());
  return (name.empty() ? "topic" : name) + ".csv";
}

// Per channel: the field layout (names, and the longest length of each sequence) found in the first pass.
struct Layout {
  const KnownType* type = nullptr;
  std::vector<std::string> names;
  std::vector<bool> sequence;
  std::vector<std::size_t> widths;  // 1 for scalars, the longest length for sequences
};

}  // namespace

std::string csv_cell(const std::string& raw) {
  const std::string text = valid_utf8(raw);
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

ExportSummary export_csv(const std::string& input, const std::string& directory,
                         const std::string& topics_regex) {
  std::optional<std::regex> filter;
  if (!topics_regex.empty()) {
    try {
      filter = std::regex(topics_regex);
    } catch (const std::regex_error& e) {
      throw std::invalid_argument("--topics: invalid regular expression '" + topics_regex + "': " + e.what());
    }
  }
  mcap::Reader reader = mcap::Reader::open(input);
  ExportSummary summary;
  std::map<std::uint16_t, Layout> layouts;
  std::set<std::uint16_t> rejected;
  std::uint64_t bad_messages = 0;
  auto note_bad = [&](const mcap::MessageView& m, const std::exception& e) {
    if (++bad_messages <= 10) {
      summary.issues.push_back("message " + std::to_string(m.header.sequence) + " on '" + m.channel.topic +
                               "' skipped: " + e.what());
    }
  };

  // Pass 1: which channels can be decoded, and the widest sequences.
  reader.for_each_message({}, mcap::ReadOrder::kLogTime, [&](const mcap::MessageView& m) {
    if (filter && !std::regex_match(m.channel.topic, *filter)) return;
    if (rejected.contains(m.channel.id)) return;
    auto it = layouts.find(m.channel.id);
    if (it == layouts.end()) {
      std::string error;
      const KnownType* type = resolve_channel(m.channel, m.schema, error);
      if (type == nullptr) {
        rejected.insert(m.channel.id);
        summary.issues.push_back(error + ": not exported");
        return;
      }
      it = layouts.emplace(m.channel.id, Layout{type, {}, {}, {}}).first;
    }
    Layout& l = it->second;
    try {
      const std::vector<Field> fields = decode_fields(*l.type, as_bytes(m.data));
      if (l.names.empty()) {
        for (const Field& f : fields) {
          l.names.push_back(f.name);
          l.sequence.push_back(f.sequence);
          l.widths.push_back(f.sequence ? 0 : 1);
        }
      }
      for (std::size_t i = 0; i < fields.size() && i < l.widths.size(); ++i) {
        if (fields[i].sequence) l.widths[i] = std::max(l.widths[i], fields[i].values.size());
      }
    } catch (const std::exception& e) {
      note_bad(m, e);
    }
  });

  std::filesystem::create_directories(directory);
  std::map<std::uint16_t, std::unique_ptr<std::ofstream>> outputs;
  for (const auto& [id, l] : layouts) {
    const std::string& topic = reader.channels().at(id).topic;
    const std::string path = (std::filesystem::path(directory) / file_name(topic)).string();
    auto out = std::make_unique<std::ofstream>(path);
    if (!*out) throw std::runtime_error("export: cannot write '" + path + "'");
    *out << "log_time_ns,publish_time_ns,sequence";
    for (std::size_t i = 0; i < l.names.size(); ++i) {
      if (!l.sequence[i]) {
        *out << "," << l.names[i];
      } else {
        for (std::size_t k = 1; k <= l.widths[i]; ++k) *out << "," << l.names[i] << k;
      }
    }
    *out << "\n";
    summary.files[topic] = path;
    summary.rows_per_topic[topic] = 0;
    outputs.emplace(id, std::move(out));
  }

  // Pass 2: the rows.
  bad_messages = 0;
  reader.for_each_message({}, mcap::ReadOrder::kLogTime, [&](const mcap::MessageView& m) {
    const auto it = layouts.find(m.channel.id);
    if (it == layouts.end()) return;
    const Layout& l = it->second;
    std::vector<Field> fields;
    try {
      fields = decode_fields(*l.type, as_bytes(m.data));
    } catch (const std::exception&) {
      return;  // reported in the first pass
    }
    std::ofstream& out = *outputs.at(m.channel.id);
    out << m.header.log_time << "," << m.header.publish_time << "," << m.header.sequence;
    for (std::size_t i = 0; i < l.names.size(); ++i) {
      const std::vector<std::string>& values = fields[i].values;
      for (std::size_t k = 0; k < l.widths[i]; ++k)
        out << "," << (k < values.size() ? csv_cell(values[k]) : "");
    }
    out << "\n";
    ++summary.rows_per_topic[m.channel.topic];
  });
  for (auto& [id, out] : outputs) {
    out->flush();
    if (!*out) throw std::runtime_error("export: write failed for '" + reader.channels().at(id).topic + "'");
  }
  if (bad_messages > 10) summary.issues.push_back(std::to_string(bad_messages - 10) + " more bad messages");
  for (const mcap::Issue& i : reader.issues()) {
    summary.issues.push_back("file @" + std::to_string(i.offset) + ": " + i.message);
  }
  return summary;
}

}  // namespace ntvarm::recorder
