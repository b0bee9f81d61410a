#include "ntvarm/launch/claims.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ntvarm::launch {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// The claim's metric of one run: max over the joints (or the chosen joint); +inf when it diverged.
double metric(const Claim& c, const RunResult& r, bool whole_run) {
  const nlohmann::json& s = r.summary;
  if (!s.is_object() || !s.value("success", false)) return kInf;
  if (s.contains("rejected_commands") && s["rejected_commands"].is_number() &&
      s["rejected_commands"].get<double>() > 0)
    return kInf;  // the plant refused torques beyond its limits: the run did not follow the law
  const auto t = s.find("tracking");
  const std::string key = whole_run ? "max_abs_error_whole_run" : c.metric;
  if (t == s.end() || !t->is_object() || !t->contains(key)) return kInf;
  const nlohmann::json& values = (*t)[key];
  double out = 0.0;
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (c.joint != 0 && static_cast<int>(j) + 1 != c.joint) continue;
    out = std::max(out, values[j].is_number() ? values[j].get<double>() : kInf);
  }
  return out;
}

const RunResult* find(const std::vector<RunResult>& runs, const std::string& label,
                      const std::string& setting) {
  for (const RunResult& r : runs) {
    if (r.label == label && (setting.empty() || r.setting == setting)) return &r;
  }
  return nullptr;
}

}  // namespace

ClaimOutcome judge(const Claim& c, const std::vector<RunResult>& runs) {
  ClaimOutcome out;
  out.text = c.text;
  out.expected_to_hold = c.expected_to_hold;
  std::vector<const RunResult*> chosen;
  for (const RunResult& r : runs) {
    if (!c.setting.empty() && r.setting != c.setting) continue;
    if (!c.runs.empty() && std::find(c.runs.begin(), c.runs.end(), r.label) == c.runs.end()) continue;
    chosen.push_back(&r);
  }
  const std::string name = c.metric + (c.joint ? " of joint " + std::to_string(c.joint) : "") +
                           (c.whole_run ? " over the whole run" : "");
  const auto value = [&](const RunResult& r) { return metric(c, r, c.whole_run); };
  // Beside a windowed max |e|, the same over the whole run (the window is a choice, Section 6.5 has none).
  const auto whole = [&](const RunResult& r) -> std::string {
    if (c.whole_run || c.metric != "max_abs_error") return "";
    const double w = metric(c, r, true);
    return " (whole run " + (std::isfinite(w) ? fmt(w) : std::string("diverged")) + ")";
  };
  std::string measured;
  if (c.check == "stable" || c.check == "bound") {
    bool holds = !chosen.empty();
    double figure = 0.0;
    for (const RunResult* r : chosen) {
      const double m = value(*r);
      const bool ok = c.check == "stable" ? m < c.value : m <= c.value;
      holds = holds && ok;
      figure = std::max(figure, m);
      measured += (measured.empty() ? "" : "; ") + r->label + ": " + name + " " +
                  (std::isfinite(m) ? fmt(m) : "diverged") + whole(*r);
    }
    out.holds = holds;
    out.figure = chosen.empty() ? kInf : figure;
    out.measured = measured + (c.check == "stable" ? " (stable: < " : " (bound: <= ") + fmt(c.value) + ")";
  } else if (c.check == "worse" || c.check == "less") {
    const RunResult* a = find(runs, c.runs.front(), c.setting);
    const RunResult* b = find(runs, c.than, c.setting);
    if (a == nullptr || b == nullptr) {
      out.measured = "run missing";
      return out;
    }
    const double ma = value(*a), mb = value(*b);
    out.holds = c.check == "worse" ? ma > c.factor * mb : ma < mb;
    out.figure = std::isfinite(ma) && std::isfinite(mb) && mb > 0 ? ma / mb : kInf;
    const std::string ratio =
        std::isfinite(ma) && std::isfinite(mb) && mb > 0 ? ", ratio " + fmt(ma / mb) : "";
    out.measured = a->label + ": " + name + " " + (std::isfinite(ma) ? fmt(ma) : "diverged") + whole(*a) +
                   "; " + b->label + ": " + (std::isfinite(mb) ? fmt(mb) : "diverged") + whole(*b) + ratio +
                   (c.check == "worse" ? " (worse: > " + fmt(c.factor) + " x)" : " (less)");
  } else if (c.check == "estimate") {
    bool holds = !chosen.empty();
    double figure = chosen.empty() ? kInf : 0.0;
    for (const RunResult* r : chosen) {
      const nlohmann::json& s = r->summary;
      const nlohmann::json* p = nullptr;
      if (s.is_object() && s.contains("final_estimate") && s["final_estimate"].is_object() &&
          s["final_estimate"].contains("parameters"))
        p = &s["final_estimate"]["parameters"];
      std::vector<std::size_t> at = c.indices;
      for (std::size_t i = at.size(); i < c.parameters.size(); ++i) at.push_back(i);
      std::size_t needed = 0;
      for (std::size_t i : at) needed = std::max(needed, i + 1);
      if (p == nullptr || p->size() < needed) {
        holds = false;
        figure = kInf;
        measured += r->label + ": no final estimate; ";
        continue;
      }
      measured += r->label + ":";
      for (std::size_t i = 0; i < c.parameters.size(); ++i) {
        const double v = (*p)[at[i]].is_number() ? (*p)[at[i]].get<double>() : kInf;
        const double rel = std::abs(v - c.parameters[i]) / std::max(std::abs(c.parameters[i]), 1e-12);
        holds = holds && rel <= c.tolerance;
        figure = std::max(figure, std::isfinite(rel) ? rel : kInf);
        measured += " " + fmt(v) + " (true " + fmt(c.parameters[i]) + ")";
      }
      measured += "; ";
    }
    out.holds = holds;
    out.figure = figure;
    out.measured = measured + "relative tolerance " + fmt(c.tolerance);
  }
  if (c.has_band) {
    out.in_band = out.figure >= c.band_low && out.figure <= c.band_high;
    out.measured +=
        "; band [" + fmt(c.band_low) + ", " + fmt(c.band_high) + "]: " + (out.in_band ? "inside" : "OUTSIDE");
  }
  return out;
}

}  // namespace ntvarm::launch
