// ntv experiment ID|all [--output DIR] [--no-plot] [--list] [--map|--maps [--per-octave N] [--jobs N]]
// Runs thesis experiments (experiments/<id>/experiment.yaml, see
// launch/include/ntvarm/launch/experiment.hpp), writes OUT/<id>/ with the runs, summary.json (each claim and
// whether it holds) and the figures. Exit code 0: every run completed and every claim came out as the
// repository expects (holds, or the documented non-reproduction); 1: otherwise; 2: a malformed experiment
// file. With --map (or --maps) the stability maps of the experiment's law are computed in process instead
// (experiment_maps.hpp).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "experiment_maps.hpp"
#include "ntvarm/launch/experiment.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {
namespace {

namespace fs = std::filesystem;

struct ExperimentVerbOptions {
  std::string which;
  std::string output = "runs/experiments";
  std::string experiments_dir = std::string(NTVARM_SOURCE_DIR) + "/experiments";
  bool no_plot = false;
  bool list = false;
  bool maps = false;
  int per_octave = 2;
  int jobs = 2;
};

std::vector<std::string> experiment_files(const ExperimentVerbOptions& o) {
  std::vector<std::string> files;
  if (fs::is_regular_file(o.which)) return {o.which};
  for (const auto& entry : fs::directory_iterator(o.experiments_dir)) {
    const fs::path file = entry.path() / "experiment.yaml";
    if (fs::exists(file) && (o.list || o.which == "all" || entry.path().filename() == o.which))
      files.push_back(file.string());
  }
  std::sort(files.begin(), files.end());  // 5.1 < 5.3 < ... < 6.5.1 < ... < 7.5
  if (files.empty())
    throw std::invalid_argument("no experiment '" + o.which + "' under " + o.experiments_dir);
  return files;
}

int run_experiments(const ExperimentVerbOptions& o) {
  std::vector<launch::Experiment> experiments;
  try {
    for (const std::string& f : experiment_files(o)) experiments.push_back(launch::load_experiment(f));
  } catch (const std::exception& e) {
    std::cerr << "ntv experiment: " << e.what() << "\n";
    return 2;
  }
  if (o.list) {
    for (const auto& e : experiments) std::printf("%-8s %s\n", e.id.c_str(), e.title.c_str());
    return 0;
  }
  launch::ExperimentOptions eo;
  eo.output_dir = o.output;
  eo.launch.bin_dir = executable_dir();
  eo.launch.print = [](const std::string& line) {
    // The nodes' own lines go to the run folders' logs; here only the runner's and the launcher's.
    if (line.rfind("experiment ", 0) == 0 || line.rfind("launch: FAILED", 0) == 0)
      std::cerr << line << std::endl;
  };
  StopFlag& stop = StopFlag::process();
  eo.launch.stop_requested = [&stop] { return stop.requested(); };
  bool all_as_expected = true;
  std::string table;
  for (const auto& e : experiments) {
    const launch::ExperimentOutcome out = launch::run_experiment(e, eo);
    if (!o.no_plot) {
      const std::string cmd = "/usr/bin/python3 '" + std::string(NTVARM_SOURCE_DIR) +
                              "/scripts/plot_experiment.py' '" + out.dir + "' > '" + out.dir + "/plots.txt'";
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "ntv experiment: plotting " << e.id << " failed (" << cmd << ")\n";
        all_as_expected = false;
      }
    }
    all_as_expected = all_as_expected && out.as_expected();
    for (std::size_t i = 0; i < out.claims.size(); ++i) {
      const launch::ClaimOutcome& c = out.claims[i];
      std::string setting;
      for (const launch::Condition& k : launch::claim_conditions(e, i)) {
        if (k.what == "sampling rate" || k.what == "law integration" || k.what == "judging window")
          setting += (setting.empty() ? "" : "; ") + k.what + " " + k.value.substr(0, k.value.find(':')) +
                     " (" + k.source + ")";
      }
      table += e.id + " | " + (c.holds ? "holds" : "does not hold") +
               (c.as_expected() ? ""
                : c.in_band     ? " (UNEXPECTED)"
                                : " (UNEXPECTED: outside its band)") +
               " | " + c.text + " | " + setting + "\n";
    }
    if (!out.runs_completed) table += e.id + " | a run did not complete\n";
    std::fprintf(stderr, "experiment %s: %.1f s, %s\n", e.id.c_str(), out.wall_time_s, out.dir.c_str());
    if (stop.requested()) break;
  }
  std::printf("%s", table.c_str());
  return all_as_expected && !stop.requested() ? 0 : 1;
}

}  // namespace

Run add_experiment_verb(CLI::App& app) {
  auto o = std::make_shared<ExperimentVerbOptions>();
  CLI::App* sub =
      app.add_subcommand("experiment", "run a thesis experiment (or all) with its plots and claims");
  sub->add_option("which", o->which,
                  "experiment id (5.1, 5.3, 5.4, 6.5.1 ... 7.5), all, or an experiment.yaml");
  sub->add_option("--output", o->output, "folder for the experiment folders")->capture_default_str();
  sub->add_option("--experiments-dir", o->experiments_dir, "where the experiment files are")
      ->capture_default_str();
  sub->add_flag("--no-plot", o->no_plot, "do not draw the figures");
  sub->add_flag("--list", o->list, "list the experiments and exit");
  sub->add_flag(
      "--map,--maps", o->maps,
      "compute and draw the stability maps (rate x discretization, rate x 1/alpha, rate x f, rate x "
      "state delay) in process instead of running the experiment; names: 5.3, 6.5.1 ... 7.5, "
      "slotine_li, all");
  sub->add_option("--per-octave", o->per_octave, "maps: rate grid points per factor 2 (250 Hz - 20 kHz)")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  sub->add_option("--jobs", o->jobs, "maps: simulations in parallel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub->callback([o, sub] {
    if (o->which.empty() && !o->list) throw CLI::RequiredError("which");
    (void)sub;
  });
  return [o] {
    if (o->maps) {
      ExperimentMapsOptions m;
      m.which = o->which;
      m.output = o->output;
      m.per_octave = o->per_octave;
      m.jobs = o->jobs;
      m.no_plot = o->no_plot;
      return run_experiment_maps(m);
    }
    return run_experiments(*o);
  };
}

}  // namespace ntvarm::cli
