// A sweep's results: point records (point.json), whether a point is done (resume), metrics read from
// summary.json by key path, and sweep.csv.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/launch/sweep_run.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool final_status(const std::string& s) { return s == "ok" || s == "failed" || s == "refused"; }

}  // namespace

json value_at(const json& document, const std::string& path) {
  const json* node = &document;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) return nullptr;
      std::size_t index = 0;
      const char* first = path.data() + i + 1;
      const char* last = path.data() + close;
      const auto r = std::from_chars(first, last, index);
      if (r.ec != std::errc() || r.ptr != last || !node->is_array() || index >= node->size()) return nullptr;
      node = &(*node)[index];
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty() || !node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
    i = end == std::string::npos ? path.size() : (path[end] == '.' ? end + 1 : end);
  }
  return *node;
}

json metric_value(const json& summary, const SweepMetric& metric) {
  const json v = value_at(summary, metric.path);
  if (metric.reduce.empty()) {
    if (v.is_number() && !std::isfinite(v.get<double>())) return nullptr;
    return v.is_primitive() ? v : json(v.dump());
  }
  if (!v.is_array() || v.empty()) return v.is_number() ? v : json(nullptr);
  double acc = metric.reduce == "max"   ? -std::numeric_limits<double>::infinity()
               : metric.reduce == "min" ? std::numeric_limits<double>::infinity()
                                        : 0.0;
  for (const json& item : v) {
    // A joint whose error is null (not finite) makes max/mean/sum unknown, not smaller.
    if (!item.is_number()) return nullptr;
    const double x = item.get<double>();
    if (metric.reduce == "max")
      acc = std::max(acc, x);
    else if (metric.reduce == "min")
      acc = std::min(acc, x);
    else
      acc += x;
  }
  if (metric.reduce == "mean") acc /= static_cast<double>(v.size());
  return std::isfinite(acc) ? json(acc) : json(nullptr);
}

json to_json(const PointRecord& r) {
  return {{"point", r.id},      {"status", r.status},          {"error", r.error}, {"overrides", r.overrides},
          {"digest", r.digest}, {"wall_time_s", r.wall_time_s}};
}

std::optional<PointRecord> point_record_from_json(const json& j) {
  if (!j.is_object()) return std::nullopt;
  try {
    PointRecord r;
    r.id = j.at("point").get<std::size_t>();
    r.status = j.at("status").get<std::string>();
    r.error = j.at("error").get<std::string>();
    r.overrides = j.at("overrides").get<std::vector<std::string>>();
    r.digest = j.at("digest").get<std::string>();
    r.wall_time_s = j.value("wall_time_s", 0.0);
    return r;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

bool point_done(const std::string& point_dir, const SweepPoint& point, const std::string& digest) {
  const std::optional<PointRecord> r = point_record_from_json(read_json_file(point_dir + "/point.json"));
  if (!r || r->id != point.id || r->overrides != point.overrides || r->digest != digest) return false;
  if (!final_status(r->status)) return false;
  if (r->status == "refused") return true;
  const json summary = read_json_file(point_dir + "/run/summary.json");
  if (!summary.is_object() || !summary.contains("success") || !summary["success"].is_boolean()) return false;
  return summary["success"].get<bool>() == (r->status == "ok");
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.dump();
  if (v.is_number()) {
    char buffer[64];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v.get<double>());
    return std::string(buffer, r.ptr);
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string sweep_csv(const Sweep& sweep, const std::string& output_dir) {
  std::ostringstream out;
  out << "point";
  for (const SweepAxis& a : sweep.axes) out << ',' << csv_field(a.name);
  for (const SweepMetric& m : sweep.metrics) out << ',' << csv_field(m.name);
  out << ",status,error,run\n";
  const std::string digest = scenario_digest(sweep.scenario);
  for (const SweepPoint& p : sweep_points(sweep)) {
    const std::string folder = "points/" + point_folder(p.id);
    const std::string dir = (fs::path(output_dir) / folder).string();
    out << p.id;
    for (const std::string& v : p.values) out << ',' << csv_field(v);
    const std::optional<PointRecord> r = point_record_from_json(read_json_file(dir + "/point.json"));
    const bool current = r && r->overrides == p.overrides && r->digest == digest;
    const json summary = current ? read_json_file(dir + "/run/summary.json") : json();
    for (const SweepMetric& m : sweep.metrics)
      out << ',' << csv_field(csv_cell(summary.is_object() ? metric_value(summary, m) : json()));
    if (current) {
      out << ',' << r->status << ',' << csv_field(r->error) << ','
          << (r->status == "refused" ? "" : folder + "/run") << "\n";
    } else {
      out << ",missing," << csv_field(r ? "the result is of other settings" : "no result") << ",\n";
    }
  }
  return out.str();
}

std::vector<std::size_t> points_to_run(const Sweep& sweep, const std::string& output_dir, bool rerun_failed) {
  const std::string digest = scenario_digest(sweep.scenario);
  std::vector<std::size_t> todo;
  for (const SweepPoint& p : sweep_points(sweep)) {
    const std::string dir = (fs::path(output_dir) / "points" / point_folder(p.id)).string();
    bool done = point_done(dir, p, digest);
    if (done && rerun_failed) {
      const auto r = point_record_from_json(read_json_file(dir + "/point.json"));
      done = r && r->status == "ok";
    }
    if (!done) todo.push_back(p.id);
  }
  return todo;
}

SweepOutcome gather_sweep(const Sweep& sweep, const std::string& output_dir) {
  SweepOutcome o;
  o.points = point_count(sweep);
  o.csv_path = (fs::path(output_dir) / "sweep.csv").string();
  const std::string csv = sweep_csv(sweep, output_dir);
  {
    std::ofstream out(o.csv_path + ".tmp");
    out << csv;
  }
  fs::rename(o.csv_path + ".tmp", o.csv_path);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // header
  const std::string digest = scenario_digest(sweep.scenario);
  for (const SweepPoint& p : sweep_points(sweep)) {
    const auto r = point_record_from_json(
        read_json_file((fs::path(output_dir) / "points" / point_folder(p.id)).string() + "/point.json"));
    const bool current = r && r->overrides == p.overrides && r->digest == digest;
    const std::string status = current ? r->status : "missing";
    if (status == "ok")
      ++o.ok;
    else if (status == "failed")
      ++o.failed;
    else if (status == "refused")
      ++o.refused;
    else if (status == "error")
      ++o.error;
    else
      ++o.missing;
  }
  return o;
}

}  // namespace ntvarm::launch
