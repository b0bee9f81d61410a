// ntv compare [--short] [--output DIR] [--league FILE] [--no-plot] [--resume] [-j N]
// Runs every manipulator controller on the same conditions: experiments/league/league.yaml is a sweep over
// conditions x controllers (docs/sweeps.md), run by the local executor into OUT/league/ (sweep.csv, a point
// folder per run), and writes OUT/league/league.md and league.html from it: max and RMS tracking error after
// the transient, torque RMS, and whether the run stayed stable. --short: the slow and fast conditions only,
// 3 s each (the test suite's version). The league starts afresh unless --resume.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/launch/sweep_run.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CompareOptions {
  std::string league = std::string(NTVARM_SOURCE_DIR) + "/experiments/league/league.yaml";
  std::string output = "runs/compare";
  bool short_version = false;
  bool no_plot = false;
  bool resume = false;
  int concurrency = 0;
};

// A run is stable when it completed, the plant applied every command and max |e| after the transient stayed
// below 1 rad (half the 2 rad motion): a diverging loop leaves that by orders of magnitude.
constexpr double kStableError = 1.0;

std::string cell(const json& v, int precision = 3) {
  if (!v.is_number()) return "—";
  std::ostringstream s;
  s.precision(precision);
  s << v.get<double>();
  return s.str();
}

std::string joints(const json& t, const char* key) {
  if (!t.is_object() || !t.contains(key)) return "—";
  std::string out;
  for (const auto& v : t[key]) out += (out.empty() ? "" : " / ") + cell(v);
  return out;
}

bool stable(const json& s) {
  if (!s.is_object() || !s.value("success", false)) return false;
  if (s.value("rejected_commands", 0) > 0) return false;
  const json& t = s["tracking"];
  if (!t.is_object() || !t.value("finite", false)) return false;
  for (const auto& v : t["max_abs_error"]) {
    if (!v.is_number() || v.get<double>() >= kStableError) return false;
  }
  return true;
}

std::string today() {
  const std::time_t now = std::time(nullptr);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M", std::localtime(&now));
  return buffer;
}

// The sweep axis of this name (the league file names its two).
const launch::SweepAxis& axis(const launch::Sweep& s, const std::string& name) {
  for (const auto& a : s.axes)
    if (a.name == name && a.kind == launch::SweepAxis::Kind::cases) return a;
  throw std::runtime_error(s.source + ": the league needs a cases axis '" + name + "'");
}

int run_compare(const CompareOptions& o) {
  launch::Sweep league;
  try {
    league = launch::load_sweep(o.league);
    if (league.axes.size() != 2)
      throw std::runtime_error(o.league + ": expected the axes condition and controller");
    axis(league, "condition");
    axis(league, "controller");
  } catch (const std::exception& e) {
    std::cerr << "ntv compare: " << e.what() << "\n";
    return 2;
  }
  if (o.short_version) {
    for (auto& a : league.axes) {
      if (a.name != "condition") continue;
      launch::SweepAxis kept = a;
      kept.values.clear();
      kept.labels.clear();
      kept.case_sets.clear();
      for (std::size_t i = 0; i < a.values.size(); ++i) {
        if (a.values[i] != "slow" && a.values[i] != "fast") continue;
        kept.values.push_back(a.values[i]);
        kept.labels.push_back(a.labels[i]);
        kept.case_sets.push_back(a.case_sets[i]);
      }
      a = kept;
    }
    league.set.insert(league.set.end(), {"duration=3", "transient=1"});
  }
  const fs::path dir = fs::path(o.output) / league.name;
  if (!o.resume) fs::remove_all(dir / "points");
  launch::SweepRunOptions ro;
  ro.output_dir = dir.string();
  ro.ntv = executable_dir() + "/ntv";
  ro.concurrency = o.concurrency;
  StopFlag& stop = StopFlag::process();
  ro.stop_requested = [&stop] { return stop.requested(); };
  const launch::SweepOutcome out = launch::run_sweep_local(league, ro);
  const launch::SweepAxis& conditions = axis(league, "condition");
  const launch::SweepAxis& controllers = axis(league, "controller");
  const bool condition_first = league.axes[0].name == "condition";

  std::ostringstream md, html;
  const std::string command = std::string("build/bin/ntv compare") + (o.short_version ? " --short" : "");
  md << "# " << league.title << "\n\nMade " << today() << " by `" << command
     << "`; per condition: max |e| and RMS |e|"
     << " per joint after the transient [rad], torque RMS per joint [N m], stable (completed, every command "
        "applied, "
     << "max |e| < " << kStableError << " rad).\n";
  html << "<!doctype html><html><head><meta charset='utf-8'><title>ntvarm league</title><style>"
       << "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;margin-bottom:1em}"
       << "td,th{border:1px solid #999;padding:4px 8px;text-align:right}td:first-child{text-align:left}"
       << ".bad{background:#fdd}img{width:45%;margin:4px}</style></head><body><h1>" << league.title
       << "</h1><p>Made " << today() << " by <code>" << command << "</code>.</p>";
  for (std::size_t c = 0; c < conditions.values.size(); ++c) {
    md << "\n## " << conditions.labels[c]
       << "\n\n| controller | max \\|e\\| | RMS \\|e\\| | torque RMS | stable |\n"
       << "| --- | --- | --- | --- | --- |\n";
    html << "<h2>" << conditions.labels[c]
         << "</h2><table><tr><th>controller</th><th>max |e|</th><th>RMS |e|</th>"
         << "<th>torque RMS</th><th>stable</th></tr>";
    std::string images;
    for (std::size_t k = 0; k < controllers.values.size(); ++k) {
      const std::size_t id =
          condition_first ? c * controllers.values.size() + k : k * conditions.values.size() + c;
      const std::string run = "points/" + launch::point_folder(id) + "/run";
      const json s = launch::read_json_file((dir / run / "summary.json").string());
      const json t = s.is_object() && s.contains("tracking") ? s["tracking"] : json();
      const bool ok = stable(s);
      const std::string& name = controllers.labels[k];
      md << "| " << name << " | " << joints(t, "max_abs_error") << " | " << joints(t, "rms_error") << " | "
         << joints(t, "torque_rms") << " | " << (ok ? "yes" : "**no**") << " |\n";
      html << "<tr" << (ok ? "" : " class='bad'") << "><td>" << name << "</td><td>"
           << joints(t, "max_abs_error") << "</td><td>" << joints(t, "rms_error") << "</td><td>"
           << joints(t, "torque_rms") << "</td><td>" << (ok ? "yes" : "no") << "</td></tr>";
      if (!o.no_plot && fs::exists(dir / run / "plant.csv")) {
        const std::string cmd = "/usr/bin/python3 '" + std::string(NTVARM_SOURCE_DIR) +
                                "/scripts/plot_run.py' '" + (dir / run).string() + "' --title '" + name +
                                ", " + conditions.labels[c] + "' > /dev/null";
        if (std::system(cmd.c_str()) == 0) images += "<img src='" + run + "/run.png' alt='" + name + "'>";
      }
    }
    html << "</table>" << images;
  }
  html << "</body></html>\n";
  std::ofstream(dir / "league.md") << md.str();
  std::ofstream(dir / "league.html") << html.str();
  std::printf("%s", md.str().c_str());
  std::fprintf(stderr, "ntv compare: %s/league.md, league.html, sweep.csv (%.1f s)\n", dir.c_str(),
               out.wall_time_s);
  return out.missing == 0 && out.error == 0 && !out.stopped ? 0 : 1;
}

}  // namespace

Run add_compare_verb(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub =
      app.add_subcommand("compare", "run every controller on the same conditions: a league table");
  sub->add_option("--league", o->league, "the league file")->capture_default_str();
  sub->add_option("--output", o->output, "folder for the league folder")->capture_default_str();
  sub->add_flag("--short", o->short_version, "slow and fast only, 3 s each");
  sub->add_flag("--no-plot", o->no_plot, "do not draw a figure per run");
  sub->add_flag("--resume", o->resume,
                "keep the runs of an earlier league in the folder (else start afresh)");
  sub->add_option("-j,--concurrency", o->concurrency, "runs at once (default: one per CPU)")
      ->check(CLI::PositiveNumber);
  return [o] { return run_compare(*o); };
}

}  // namespace ntvarm::cli
