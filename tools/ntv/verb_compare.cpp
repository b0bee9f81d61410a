// ntv compare [--short] [--output DIR] [--league FILE] [--no-plot]
// Runs every manipulator controller on the same conditions (experiments/league/league.yaml: the conditions
// are its settings, the controllers its runs) and writes OUT/league/league.md and league.html: max and RMS
// tracking error after the transient, torque RMS, and whether the run stayed stable. --short: the slow and
// fast conditions only, 3 s each (the test suite's version).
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

#include "ntvarm/launch/experiment.hpp"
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

int run_compare(const CompareOptions& o) {
  launch::Experiment league;
  try {
    league = launch::load_experiment(o.league);
  } catch (const std::exception& e) {
    std::cerr << "ntv compare: " << e.what() << "\n";
    return 2;
  }
  if (o.short_version) {
    std::vector<launch::ExperimentSetting> kept;
    for (auto s : league.settings) {
      if (s.name != "slow" && s.name != "fast") continue;
      s.overrides.insert(s.overrides.end(), {"duration=3", "transient=1"});
      kept.push_back(std::move(s));
    }
    league.settings = kept;
  }
  launch::ExperimentOptions eo;
  eo.output_dir = o.output;
  eo.launch.bin_dir = executable_dir();
  eo.launch.print = [](const std::string& line) {
    if (line.rfind("experiment ", 0) == 0 && line.find(": claim") == std::string::npos)
      std::cerr << line << "\n";
  };
  StopFlag& stop = StopFlag::process();
  eo.launch.stop_requested = [&stop] { return stop.requested(); };
  const launch::ExperimentOutcome out = launch::run_experiment(league, eo);
  std::ifstream in(fs::path(out.dir) / "experiment.json");
  const json e = json::parse(in);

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
  for (const auto& setting : league.settings) {
    md << "\n## " << setting.label << "\n\n| controller | max \\|e\\| | RMS \\|e\\| | torque RMS | stable |\n"
       << "| --- | --- | --- | --- | --- |\n";
    html << "<h2>" << setting.label << "</h2><table><tr><th>controller</th><th>max |e|</th><th>RMS |e|</th>"
         << "<th>torque RMS</th><th>stable</th></tr>";
    std::string images;
    for (const auto& r : e["runs"]) {
      if (r["setting"] != setting.name) continue;
      const fs::path dir = fs::path(out.dir) / r["dir"].get<std::string>();
      json s;
      if (std::ifstream f(dir / "summary.json"); f) s = json::parse(f, nullptr, false);
      const json t = s.is_object() && s.contains("tracking") ? s["tracking"] : json();
      const bool ok = stable(s);
      const std::string name = r["run"].get<std::string>();
      md << "| " << name << " | " << joints(t, "max_abs_error") << " | " << joints(t, "rms_error") << " | "
         << joints(t, "torque_rms") << " | " << (ok ? "yes" : "**no**") << " |\n";
      html << "<tr" << (ok ? "" : " class='bad'") << "><td>" << name << "</td><td>"
           << joints(t, "max_abs_error") << "</td><td>" << joints(t, "rms_error") << "</td><td>"
           << joints(t, "torque_rms") << "</td><td>" << (ok ? "yes" : "no") << "</td></tr>";
      if (!o.no_plot) {
        const std::string cmd = "/usr/bin/python3 '" + std::string(NTVARM_SOURCE_DIR) +
                                "/scripts/plot_run.py' '" + dir.string() + "' --title '" + name + ", " +
                                setting.label + "' > /dev/null";
        if (std::system(cmd.c_str()) == 0) {
          images += "<img src='" + r["dir"].get<std::string>() + "/run.png' alt='" + name + "'>";
        }
      }
    }
    html << "</table>" << images;
  }
  html << "</body></html>\n";
  std::ofstream(fs::path(out.dir) / "league.md") << md.str();
  std::ofstream(fs::path(out.dir) / "league.html") << html.str();
  std::printf("%s", md.str().c_str());
  std::fprintf(stderr, "ntv compare: %s/league.md, league.html (%.1f s)\n", out.dir.c_str(), out.wall_time_s);
  return out.runs_completed && !stop.requested() ? 0 : 1;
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
  return [o] { return run_compare(*o); };
}

}  // namespace ntvarm::cli
