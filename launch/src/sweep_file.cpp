// Reading a sweep file (the format is in sweep.hpp and docs/sweeps.md).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/node/yaml_fields.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;

std::string shortest(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

// A YAML value as the text an override takes (flow style for lists and maps).
std::string yaml_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::vector<std::string> string_list(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence()) f.fail(node, key, "expected a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(f.text(node[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

// linear: {from, to, count} (both ends included); log: the same, evenly spaced in log10.
std::vector<std::string> range(const YamlFields& f, const YAML::Node& node, const std::string& key,
                               bool log) {
  f.only_keys(node, key, {"from", "to", "count"});
  const double from = f.number(f.required(node, key, "from"), key + ".from");
  const double to = f.number(f.required(node, key, "to"), key + ".to");
  const std::uint64_t count = f.count(f.required(node, key, "count"), key + ".count");
  if (count < 1 || count > 100000) f.fail(node["count"], key + ".count", "expected 1..100000");
  if (log && (from <= 0.0 || to <= 0.0)) f.fail(node, key, "a log range needs from > 0 and to > 0");
  if (count == 1 && from != to) f.fail(node["count"], key + ".count", "one step needs from == to");
  std::vector<std::string> values;
  for (std::uint64_t i = 0; i < count; ++i) {
    const double s = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    double v = log ? std::pow(10.0, std::log10(from) + s * (std::log10(to) - std::log10(from)))
                   : from + s * (to - from);
    if (i == 0) v = from;  // the ends exactly as written, not as the formula rounds them
    if (i + 1 == count) v = to;
    values.push_back(shortest(v));
  }
  return values;
}

SweepAxis parse_axis(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  f.only_keys(node, key, {"name", "path", "values", "linear", "log", "cases"});
  SweepAxis a;
  const int kinds =
      (node["values"] ? 1 : 0) + (node["linear"] ? 1 : 0) + (node["log"] ? 1 : 0) + (node["cases"] ? 1 : 0);
  if (kinds != 1) f.fail(node, key, "give exactly one of values, linear, log, cases");
  if (node["cases"]) {
    a.kind = SweepAxis::Kind::cases;
    a.name = f.text(f.required(node, key, "name"), key + ".name");
    if (node["path"]) f.fail(node["path"], key + ".path", "cases set their own paths");
    const YAML::Node cases = node["cases"];
    if (!cases.IsSequence() || cases.size() == 0) f.fail(cases, key + ".cases", "expected a non-empty list");
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const std::string where = key + ".cases[" + std::to_string(i) + "]";
      f.only_keys(cases[i], where, {"name", "label", "set"});
      if (!cases[i]["name"] && !cases[i]["label"]) f.fail(cases[i], where, "give a name or a label");
      const std::string name = cases[i]["name"] ? f.text(cases[i]["name"], where + ".name")
                                                : f.text(cases[i]["label"], where + ".label");
      a.values.push_back(name);
      a.labels.push_back(cases[i]["label"] ? f.text(cases[i]["label"], where + ".label") : name);
      a.case_sets.push_back(cases[i]["set"] ? string_list(f, cases[i]["set"], where + ".set")
                                            : std::vector<std::string>{});
    }
    return a;
  }
  a.path = f.text(f.required(node, key, "path"), key + ".path");
  a.name = node["name"] ? f.text(node["name"], key + ".name") : a.path;
  if (const YAML::Node v = node["values"]) {
    if (!v.IsSequence() || v.size() == 0) f.fail(v, key + ".values", "expected a non-empty list");
    for (const YAML::Node& item : v) a.values.push_back(yaml_text(item));
  } else if (node["linear"]) {
    a.kind = SweepAxis::Kind::linear;
    a.values = range(f, node["linear"], key + ".linear", false);
  } else {
    a.kind = SweepAxis::Kind::log;
    a.values = range(f, node["log"], key + ".log", true);
  }
  a.labels = a.values;
  return a;
}

SweepMetric parse_metric(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  SweepMetric m;
  if (node.IsScalar()) {
    m.path = m.name = f.text(node, key);
    return m;
  }
  f.only_keys(node, key, {"name", "path", "reduce"});
  m.path = f.text(f.required(node, key, "path"), key + ".path");
  m.name = node["name"] ? f.text(node["name"], key + ".name") : m.path;
  if (node["reduce"]) {
    m.reduce = f.text(node["reduce"], key + ".reduce");
    if (m.reduce != "max" && m.reduce != "min" && m.reduce != "mean" && m.reduce != "sum")
      f.fail(node["reduce"], key + ".reduce", "expected max, min, mean or sum");
  }
  return m;
}

}  // namespace

Sweep parse_sweep(const std::string& text, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = parse_yaml(text, source);
  const YamlFields f(source);
  f.only_keys(root, "",
              {"name", "title", "scenario", "set", "axes", "seeds", "metrics", "plots", "executor",
               "concurrency", "slurm"});
  Sweep s;
  s.source = source;
  s.name = root["name"] ? f.text(root["name"], "name") : fs::path(source).stem().string();
  if (s.name.empty() || s.name.find('/') != std::string::npos) f.fail(root["name"], "name", "a folder name");
  s.title = root["title"] ? f.text(root["title"], "title") : s.name;
  const fs::path scenario = f.text(f.required(root, "", "scenario"), "scenario");
  s.scenario =
      (scenario.is_absolute() ? scenario : fs::path(base_dir) / scenario).lexically_normal().string();
  if (!fs::is_regular_file(s.scenario)) f.fail(root["scenario"], "scenario", "no file " + s.scenario);
  if (root["set"]) s.set = string_list(f, root["set"], "set");

  const YAML::Node axes = f.required(root, "", "axes");
  if (!axes.IsSequence()) f.fail(axes, "axes", "expected a list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const std::string key = "axes[" + std::to_string(i) + "]";
    s.axes.push_back(parse_axis(f, axes[i], key));
    if (!names.insert(s.axes.back().name).second) f.fail(axes[i], key + ".name", "two axes of this name");
  }
  if (const YAML::Node seeds = root["seeds"]) {
    SweepAxis a;
    a.name = a.path = "seed";
    a.kind = SweepAxis::Kind::seeds;
    if (seeds.IsScalar()) {
      const std::uint64_t n = f.count(seeds, "seeds");
      if (n < 1) f.fail(seeds, "seeds", "at least 1");
      for (std::uint64_t k = 1; k <= n; ++k) a.values.push_back(std::to_string(k));
    } else if (seeds.IsSequence() && seeds.size() > 0) {
      for (std::size_t i = 0; i < seeds.size(); ++i)
        a.values.push_back(std::to_string(f.count(seeds[i], "seeds[" + std::to_string(i) + "]")));
    } else {
      f.fail(seeds, "seeds", "expected a count or a non-empty list of seeds");
    }
    a.labels = a.values;
    if (!names.insert(a.name).second) f.fail(seeds, "seeds", "an axis is already named seed");
    s.axes.push_back(std::move(a));
  }
  if (s.axes.empty()) f.fail(axes, "axes", "at least one axis");

  if (const YAML::Node metrics = root["metrics"]) {
    if (!metrics.IsSequence()) f.fail(metrics, "metrics", "expected a list");
    std::set<std::string> metric_names;
    for (std::size_t i = 0; i < metrics.size(); ++i) {
      const std::string key = "metrics[" + std::to_string(i) + "]";
      s.metrics.push_back(parse_metric(f, metrics[i], key));
      const std::string& n = s.metrics.back().name;
      if (names.count(n) || !metric_names.insert(n).second)
        f.fail(metrics[i], key, "the column '" + n + "' exists already");
    }
  }
  if (const YAML::Node plots = root["plots"]) {
    if (!plots.IsSequence()) f.fail(plots, "plots", "expected a list");
    for (std::size_t i = 0; i < plots.size(); ++i) {
      const std::string key = "plots[" + std::to_string(i) + "]";
      f.only_keys(plots[i], key, {"metric", "x", "y"});
      SweepPlot p;
      p.metric = f.text(f.required(plots[i], key, "metric"), key + ".metric");
      p.x = f.text(f.required(plots[i], key, "x"), key + ".x");
      if (plots[i]["y"]) p.y = f.text(plots[i]["y"], key + ".y");
      bool known = false;
      for (const SweepMetric& m : s.metrics) known = known || m.name == p.metric;
      if (!known) f.fail(plots[i]["metric"], key + ".metric", "no metric '" + p.metric + "'");
      if (!names.count(p.x)) f.fail(plots[i]["x"], key + ".x", "no axis '" + p.x + "'");
      if (!p.y.empty() && (!names.count(p.y) || p.y == p.x))
        f.fail(plots[i]["y"], key + ".y", "expected another axis's name");
      s.plots.push_back(p);
    }
  }
  if (root["executor"]) {
    s.executor = f.text(root["executor"], "executor");
    if (s.executor != "local" && s.executor != "slurm")
      f.fail(root["executor"], "executor", "expected local or slurm");
  }
  if (root["concurrency"]) s.concurrency = static_cast<int>(f.count(root["concurrency"], "concurrency"));
  if (const YAML::Node slurm = root["slurm"]) {
    f.only_keys(slurm, "slurm", {"partition", "time", "cpus_per_task", "options"});
    if (slurm["partition"]) s.slurm.partition = f.text(slurm["partition"], "slurm.partition");
    if (slurm["time"]) s.slurm.time = f.text(slurm["time"], "slurm.time");
    if (slurm["cpus_per_task"]) {
      s.slurm.cpus_per_task = static_cast<int>(f.count(slurm["cpus_per_task"], "slurm.cpus_per_task"));
      if (s.slurm.cpus_per_task < 1) f.fail(slurm["cpus_per_task"], "slurm.cpus_per_task", "at least 1");
    }
    if (slurm["options"]) s.slurm.options = string_list(f, slurm["options"], "slurm.options");
  }
  return s;
}

Sweep load_sweep(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw YamlError(path + ": cannot read the sweep file");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path absolute = fs::absolute(path);
  return parse_sweep(text.str(), path, absolute.parent_path().string());
}

}  // namespace ntvarm::launch
