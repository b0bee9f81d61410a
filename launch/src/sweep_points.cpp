// The grid of a sweep: point ids, each point's values and overrides, and the description in sweep.json.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ntvarm/launch/sweep.hpp"

namespace ntvarm::launch {

std::size_t point_count(const Sweep& sweep) {
  std::size_t n = 1;
  for (const SweepAxis& a : sweep.axes) n *= a.values.size();
  return n;
}

SweepPoint sweep_point(const Sweep& sweep, std::size_t id) {
  if (id >= point_count(sweep)) {
    throw std::out_of_range("point " + std::to_string(id) + ": the sweep has " +
                            std::to_string(point_count(sweep)) + " points");
  }
  SweepPoint p;
  p.id = id;
  std::vector<std::size_t> index(sweep.axes.size());
  std::size_t rest = id;
  for (std::size_t k = sweep.axes.size(); k-- > 0;) {  // the last axis varies fastest
    index[k] = rest % sweep.axes[k].values.size();
    rest /= sweep.axes[k].values.size();
  }
  p.overrides = sweep.set;
  for (std::size_t k = 0; k < sweep.axes.size(); ++k) {
    const SweepAxis& a = sweep.axes[k];
    p.values.push_back(a.values[index[k]]);
    if (a.kind == SweepAxis::Kind::cases) {
      const auto& set = a.case_sets[index[k]];
      p.overrides.insert(p.overrides.end(), set.begin(), set.end());
    } else {
      p.overrides.push_back(a.path + "=" + a.values[index[k]]);
    }
  }
  return p;
}

std::vector<SweepPoint> sweep_points(const Sweep& sweep) {
  std::vector<SweepPoint> points;
  const std::size_t n = point_count(sweep);
  points.reserve(n);
  for (std::size_t id = 0; id < n; ++id) points.push_back(sweep_point(sweep, id));
  return points;
}

std::string point_folder(std::size_t id) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%04zu", id);
  return buffer;
}

std::string scenario_digest(const std::string& scenario_path) {
  std::ifstream in(scenario_path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + scenario_path);
  std::ostringstream text;
  text << in.rdbuf();
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (const unsigned char c : text.str()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

nlohmann::json sweep_description(const Sweep& sweep) {
  using nlohmann::json;
  const auto kind_name = [](SweepAxis::Kind k) {
    switch (k) {
      case SweepAxis::Kind::values:
        return "values";
      case SweepAxis::Kind::linear:
        return "linear";
      case SweepAxis::Kind::log:
        return "log";
      case SweepAxis::Kind::cases:
        return "cases";
      case SweepAxis::Kind::seeds:
        return "seeds";
    }
    return "values";
  };
  json axes = json::array();
  for (const SweepAxis& a : sweep.axes) {
    axes.push_back({{"name", a.name},
                    {"kind", kind_name(a.kind)},
                    {"path", a.path},
                    {"values", a.values},
                    {"labels", a.labels}});
  }
  json metrics = json::array();
  for (const SweepMetric& m : sweep.metrics)
    metrics.push_back({{"name", m.name}, {"path", m.path}, {"reduce", m.reduce}});
  json plots = json::array();
  for (const SweepPlot& p : sweep.plots) plots.push_back({{"metric", p.metric}, {"x", p.x}, {"y", p.y}});
  json points = json::array();
  for (const SweepPoint& p : sweep_points(sweep))
    points.push_back({{"point", p.id},
                      {"folder", "points/" + point_folder(p.id)},
                      {"values", p.values},
                      {"overrides", p.overrides}});
  return {{"name", sweep.name},         {"title", sweep.title}, {"source", sweep.source},
          {"scenario", sweep.scenario}, {"set", sweep.set},     {"axes", axes},
          {"metrics", metrics},         {"plots", plots},       {"points", points}};
}

}  // namespace ntvarm::launch
