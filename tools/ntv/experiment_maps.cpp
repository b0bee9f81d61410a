#include "experiment_maps.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ntvarm/experiments/stability_map.hpp"

namespace ntvarm::cli {
namespace {

namespace fs = std::filesystem;
namespace ex = ntvarm::experiments;
using nlohmann::json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json to_json(const ex::ClaimCheck& c) {
  return {{"holds", c.holds},
          {"figure", finite_or_null(c.figure)},
          {"whole_run_figure", finite_or_null(c.whole_run_figure)},
          {"divergence_time", finite_or_null(c.earliest_divergence)}};
}

// One simulation cell of a scan or a map; all cells of a run are computed in parallel.
struct Cell {
  std::string subject;
  ex::MapPoint point;
  ex::ClaimCheck result;
};

void run_cells(std::vector<Cell>& cells, int jobs) {
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < cells.size(); i = next++) {
      cells[i].result = ex::check_claim(cells[i].subject, cells[i].point);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, jobs); ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
}

std::vector<std::string> subjects_of(const std::string& which) {
  if (which == "all") {
    std::vector<std::string> all;
    for (const ex::MapSubject& s : ex::map_subjects()) all.push_back(s.id);
    return all;
  }
  if (which == "5.3") return {"robot_mrac"};
  if (which == "league") return {"slotine_li"};
  ex::map_subject(which);  // throws for an unknown name
  return {which};
}

struct MapSpec {
  std::string name, y_name, y_key;  // y_key: inverse_alpha, frequency, delay
  std::string subject;
  ntvarm::AdaptiveLawIntegration integration;
  std::vector<double> ys, thesis_ys;
};

// The two-dimensional maps drawn for a subject.
std::vector<MapSpec> maps_of(const std::string& subject) {
  using I = ntvarm::AdaptiveLawIntegration;
  std::vector<MapSpec> maps;
  const std::vector<double> delays = {0, 1, 2, 3, 5, 8};
  if (subject == "6.5.1") {
    for (I i : {I::previous_sample_euler, I::implicit_euler}) {
      maps.push_back({"rate_x_inverse_alpha_" + to_string(i),
                      "1/alpha_m = 1/alpha_v",
                      "inverse_alpha",
                      subject,
                      i,
                      {0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20},
                      {10, 2, 1, 0.5, 0.1}});
    }
  } else if (subject == "6.5.2") {
    maps.push_back({"rate_x_inverse_alpha_previous_sample_euler",
                    "1/alpha_m = 1/alpha_v (K family)",
                    "inverse_alpha",
                    subject,
                    I::previous_sample_euler,
                    {0.1, 0.5, 1, 2, 10},
                    {}});
  } else if (subject == "6.5.3") {
    for (I i : {I::previous_sample_euler, I::implicit_euler}) {
      maps.push_back({"rate_x_frequency_" + to_string(i),
                      "f [Hz] of q_d = 1 + sin(2 pi f t)",
                      "frequency",
                      subject,
                      i,
                      {0.25, 0.5, 1, 1.5, 2, 3, 4},
                      {0.5, 2}});
    }
    maps.push_back({"rate_x_delay_previous_sample_euler",
                    "state delay [control steps]",
                    "delay",
                    subject,
                    I::previous_sample_euler,
                    delays,
                    {0}});
  } else if (subject == "robot_mrac" || subject == "slotine_li") {
    maps.push_back({"rate_x_delay_current_sample_euler",
                    "state delay [control steps]",
                    "delay",
                    subject,
                    I::current_sample_euler,
                    delays,
                    {0}});
  }
  return maps;
}

std::string escaped(const std::string& text) {  // a Markdown table cell
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string rate_text(double r) {
  if (!std::isfinite(r)) return "above 20 kHz";
  char b[32];
  if (r >= 1000.0)
    std::snprintf(b, sizeof b, "%.3g kHz", r / 1000.0);
  else
    std::snprintf(b, sizeof b, "%.0f Hz", r);
  return b;
}

}  // namespace

int run_experiment_maps(const ExperimentMapsOptions& o) {
  std::vector<std::string> subjects;
  try {
    subjects = subjects_of(o.which);
  } catch (const std::exception& e) {
    std::cerr << "ntv experiment --map: " << e.what() << "\n";
    return 2;
  }
  const auto started = std::chrono::steady_clock::now();
  const std::vector<double> rates = ex::log_rate_grid(250.0, 20000.0, o.per_octave);
  const fs::path dir = fs::path(o.output) / "maps";
  fs::create_directories(dir);

  // Every cell of every subject first, so the threads stay busy across subjects.
  std::vector<Cell> cells;
  struct Plan {
    std::string subject;
    std::vector<ntvarm::AdaptiveLawIntegration> integrations;
    std::size_t scan_first = 0;
    std::vector<MapSpec> maps;
    std::vector<std::size_t> map_first;
  };
  std::vector<Plan> plans;
  for (const std::string& s : subjects) {
    Plan p;
    p.subject = s;
    if (ex::map_subject(s).has_discretizations) {
      for (auto i : ntvarm::adaptive_law_integrations()) p.integrations.push_back(i);
    } else {
      p.integrations = {ntvarm::AdaptiveLawIntegration::current_sample_euler};  // unused by the law
    }
    p.scan_first = cells.size();
    for (auto i : p.integrations) {
      for (double r : rates) cells.push_back({s, {r, i, 0, {}, {}}, {}});
    }
    p.maps = maps_of(s);
    for (const MapSpec& m : p.maps) {
      p.map_first.push_back(cells.size());
      for (double y : m.ys) {
        for (double r : rates) {
          ex::MapPoint pt{r, m.integration, 0, {}, {}};
          if (m.y_key == "inverse_alpha") pt.inverse_alpha = y;
          if (m.y_key == "frequency") pt.frequency = y;
          if (m.y_key == "delay") pt.state_delay_steps = static_cast<int>(y);
          cells.push_back({s, pt, {}});
        }
      }
    }
    plans.push_back(std::move(p));
  }
  std::fprintf(stderr, "ntv experiment --map: %zu simulations of %zu subject(s) on %d thread(s)\n",
               cells.size(), subjects.size(), o.jobs);
  run_cells(cells, o.jobs);

  std::ostringstream table;
  table << "| subject | claim | thesis rate | previous-sample Euler | current-sample Euler | implicit Euler "
           "| exact "
           "hold |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Plan& p : plans) {
    const ex::MapSubject& subject = ex::map_subject(p.subject);
    json j = {{"subject", p.subject},
              {"claim", subject.claim},
              {"thesis_rate", subject.thesis_rate},
              {"rate_source", subject.rate_source},
              {"has_discretizations", subject.has_discretizations},
              {"rates", rates}};
    json scans = json::array();
    table << "| " << p.subject << " | " << escaped(subject.claim) << " | "
          << (subject.thesis_rate > 0 ? rate_text(subject.thesis_rate) + ", " + subject.rate_source
                                      : subject.rate_source)
          << " |";
    std::size_t at = p.scan_first;
    std::vector<std::string> by_integration(4, "n/a");
    for (auto i : p.integrations) {
      std::vector<ex::ClaimCheck> checks;
      json row = json::array();
      for (std::size_t k = 0; k < rates.size(); ++k) {
        checks.push_back(cells[at].result);
        row.push_back(to_json(cells[at].result));
        ++at;
      }
      bool below = false;
      const double minimum = ex::minimum_rate(rates, checks, &below);
      scans.push_back({{"integration", subject.has_discretizations ? to_string(i) : "n/a"},
                       {"checks", row},
                       {"minimum_rate", finite_or_null(minimum)},
                       {"holds_below_minimum", below}});
      const std::string text = rate_text(minimum) + (below ? " (also holds at some lower rate)" : "");
      if (!subject.has_discretizations) {
        by_integration.assign(4, "");
        by_integration[0] = text + " (no adaptive ODE: one run serves every column)";
      } else {
        const auto& all = ntvarm::adaptive_law_integrations();
        by_integration[static_cast<std::size_t>(std::find(all.begin(), all.end(), i) - all.begin())] = text;
      }
    }
    for (const std::string& t : by_integration) table << " " << t << " |";
    table << "\n";
    j["scans"] = scans;
    json maps = json::array();
    for (std::size_t m = 0; m < p.maps.size(); ++m) {
      const MapSpec& spec = p.maps[m];
      json grid = json::array();
      std::size_t c = p.map_first[m];
      for (std::size_t y = 0; y < spec.ys.size(); ++y) {
        json row = json::array();
        for (std::size_t k = 0; k < rates.size(); ++k) row.push_back(to_json(cells[c++].result));
        grid.push_back(row);
      }
      maps.push_back({{"name", spec.name},
                      {"y_name", spec.y_name},
                      {"integration", to_string(spec.integration)},
                      {"ys", spec.ys},
                      {"thesis_ys", spec.thesis_ys},
                      {"cells", grid}});
    }
    j["maps"] = maps;
    std::ofstream(dir / (p.subject + ".json")) << j.dump(1) << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::ofstream(dir / "minimum_rates.md") << table.str();
  std::printf("%s", table.str().c_str());
  std::fprintf(stderr, "ntv experiment --map: %.1f s, %s\n", wall, dir.string().c_str());
  if (!o.no_plot) {
    const std::string cmd = "/usr/bin/python3 '" + std::string(NTVARM_SOURCE_DIR) +
                            "/scripts/plot_stability_maps.py' '" + dir.string() + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "ntv experiment --map: drawing failed (" << cmd << ")\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace ntvarm::cli
