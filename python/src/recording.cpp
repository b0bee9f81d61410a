// ntvarm.Recording: an MCAP recording read through the project's own reader and decoded with the IDL types,
// the same decoding as `recorder export --csv` (one row per message in log-time order, sequences padded to
// the widest sample of the topic), as numpy arrays instead of text.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/recorder/message_fields.hpp"

namespace py = pybind11;

namespace ntvarm::python {

namespace {

using recorder::Field;
using recorder::FieldKind;

// One column being collected: the texts of every row (one per element for a sequence).
struct Column {
  std::string name;
  bool sequence = false;
  FieldKind kind = FieldKind::text;
  std::vector<std::vector<std::string>> rows;
};

double to_double(const std::string& s) { return s.empty() ? std::nan("") : std::strtod(s.c_str(), nullptr); }

py::object to_array(const Column& c) {
  const auto n = static_cast<py::ssize_t>(c.rows.size());
  if (c.kind == FieldKind::text) {
    py::list out;
    for (const auto& r : c.rows) out.append(py::str(r.empty() ? std::string() : r.front()));
    return py::module_::import("numpy").attr("array")(out, py::arg("dtype") = "object");
  }
  if (!c.sequence) {
    if (c.kind == FieldKind::integer) {
      // Counters and steps are unsigned 64-bit; a negative value (an enum, a wall time) fits int64 too.
      bool negative = false;
      for (const auto& r : c.rows) negative = negative || (!r.empty() && r.front()[0] == '-');
      if (negative) {
        py::array_t<std::int64_t> a(n);
        auto v = a.mutable_unchecked<1>();
        for (py::ssize_t i = 0; i < n; ++i) v(i) = std::strtoll(c.rows[i].front().c_str(), nullptr, 10);
        return a;
      }
      py::array_t<std::uint64_t> a(n);
      auto v = a.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) v(i) = std::strtoull(c.rows[i].front().c_str(), nullptr, 10);
      return a;
    }
    py::array_t<double> a(n);
    auto v = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) v(i) = to_double(c.rows[i].front());
    return a;
  }
  std::size_t width = 0;
  for (const auto& r : c.rows) width = std::max(width, r.size());
  py::array_t<double> a({n, static_cast<py::ssize_t>(width)});
  auto v = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < width; ++k) {
      v(i, static_cast<py::ssize_t>(k)) = k < c.rows[i].size() ? to_double(c.rows[i][k]) : std::nan("");
    }
  }
  return a;
}

class Recording {
 public:
  explicit Recording(std::string path) : path_(std::move(path)), reader_(mcap::Reader::open(path_)) {}

  std::string path() const { return path_; }

  // topic -> {"type": schema name, "count": messages}
  py::dict topics() {
    std::map<std::string, std::pair<std::string, std::uint64_t>> t;
    for (const auto& [id, ch] : reader_.channels()) {
      const auto s = reader_.schemas().find(ch.schema_id);
      t[ch.topic].first = s == reader_.schemas().end() ? "" : s->second.name;
    }
    reader_.for_each_message({}, mcap::ReadOrder::kFile,
                             [&](const mcap::MessageView& m) { ++t[m.channel.topic].second; });
    py::dict out;
    for (const auto& [topic, v] : t) {
      py::dict d;
      d["type"] = v.first;
      d["count"] = v.second;
      out[py::str(topic)] = d;
    }
    return out;
  }

  std::vector<std::string> issues() const {
    std::vector<std::string> out;
    for (const auto& i : reader_.issues()) out.push_back(std::to_string(i.offset) + ": " + i.message);
    return out;
  }

  py::dict to_numpy(const std::string& topic) {
    std::vector<std::uint64_t> log_time, publish_time, sequence;
    std::vector<Column> columns;
    std::string error;
    bool found = false;
    mcap::ReadFilter filter;
    filter.topics = {topic};
    reader_.for_each_message(filter, mcap::ReadOrder::kLogTime, [&](const mcap::MessageView& m) {
      found = true;
      const recorder::KnownType* type = recorder::resolve_channel(m.channel, m.schema, error);
      if (type == nullptr) return;
      std::vector<Field> fields;
      try {
        fields = recorder::decode_fields(
            *type,
            std::span<const std::byte>(reinterpret_cast<const std::byte*>(m.data.data()), m.data.size()));
      } catch (const std::invalid_argument&) {
        return;  // not a valid sample of its type: left out, as the CSV export leaves it out
      }
      if (columns.empty()) {
        for (const Field& f : fields) columns.push_back({f.name, f.sequence, f.kind, {}});
      }
      if (fields.size() != columns.size()) return;
      log_time.push_back(m.header.log_time);
      publish_time.push_back(m.header.publish_time);
      sequence.push_back(m.header.sequence);
      for (std::size_t i = 0; i < fields.size(); ++i) columns[i].rows.push_back(std::move(fields[i].values));
    });
    if (!found) throw py::key_error("no messages on topic '" + topic + "' in " + path_);
    if (log_time.empty())
      throw py::value_error(error.empty() ? "no decodable message on '" + topic + "'" : error);
    py::dict out;
    out["log_time_ns"] =
        py::array_t<std::uint64_t>(static_cast<py::ssize_t>(log_time.size()), log_time.data());
    out["publish_time_ns"] =
        py::array_t<std::uint64_t>(static_cast<py::ssize_t>(publish_time.size()), publish_time.data());
    out["sequence"] = py::array_t<std::uint64_t>(static_cast<py::ssize_t>(sequence.size()), sequence.data());
    for (const Column& c : columns) out[py::str(c.name)] = to_array(c);
    return out;
  }

 private:
  std::string path_;
  mcap::Reader reader_;
};

}  // namespace

void bind_recording(py::module_& m) {
  py::class_<Recording>(m, "_Recording")
      .def(py::init<std::string>(), py::arg("path"))
      .def_property_readonly("path", &Recording::path)
      .def("topics", &Recording::topics)
      .def_property_readonly("issues", &Recording::issues)
      .def("to_numpy", &Recording::to_numpy, py::arg("topic"));
}

}  // namespace ntvarm::python
