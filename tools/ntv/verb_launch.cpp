// ntv launch SCENARIO.yaml [--set KEY=VALUE ...] [--runs-dir DIR | --run-dir DIR] [--domain D] [--no-plot]
// Runs the node set a scenario describes (see launch/include/ntvarm/launch/scenario.hpp) and writes its run
// folder. Exit code 0: the run completed; 1: a node failed or the run was stopped; 2: the scenario was
// refused.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "ntvarm/launch/launcher.hpp"
#include "ntvarm/launch/scenario_overrides.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {
namespace {

struct LaunchVerbOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string runs_dir = "runs";
  std::string run_dir;
  int domain = -1;
  bool no_plot = false;
  bool quiet = false;
  bool verbose = false;
};

int run_launch(const LaunchVerbOptions& o) {
  launch::Scenario scenario;
  try {
    YAML::Node doc = load_yaml_file(o.scenario);
    launch::apply_overrides(doc, o.overrides);
    scenario =
        launch::parse_scenario(doc, o.scenario, std::filesystem::path(o.scenario).parent_path().string());
  } catch (const std::exception& e) {
    std::cerr << "ntv launch: scenario refused: " << e.what() << "\n";
    return 2;
  }
  launch::LaunchOptions lo;
  lo.bin_dir = executable_dir();
  lo.runs_dir = o.runs_dir;
  lo.run_dir = o.run_dir;
  if (o.domain >= 0) lo.domain = static_cast<std::uint32_t>(o.domain);
  lo.progress = !o.quiet;
  lo.verbose = o.verbose;
  StopFlag& stop = StopFlag::process();
  lo.stop_requested = [&stop] { return stop.requested(); };
  const launch::LaunchResult r = launch::launch(scenario, lo);
  if (!o.no_plot && std::filesystem::exists(r.run_dir + "/plant.csv")) {
    const std::string script = std::string(NTVARM_SOURCE_DIR) + "/scripts/plot_run.py";
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + r.run_dir + "' --title '" +
                            scenario.name + " (" +
                            scenario.robot.substr(scenario.robot.find_last_of('/') + 1) + ")' >/dev/null";
    if (std::system(cmd.c_str()) != 0)
      std::cerr << "ntv launch: plotting failed (" << cmd << ")\n";
    else
      std::cerr << "ntv launch: plot " << r.run_dir << "/run.png\n";
  }
  std::printf("%s\n", r.summary_path.c_str());
  return r.success ? 0 : 1;
}

}  // namespace

Run add_launch_verb(CLI::App& app) {
  auto o = std::make_shared<LaunchVerbOptions>();
  CLI::App* sub =
      app.add_subcommand("launch", "run the node set a scenario file describes, into a run folder");
  sub->add_option("scenario", o->scenario, "scenario YAML file")->required()->check(CLI::ExistingFile);
  sub->add_option("--set", o->overrides,
                  "KEY.PATH=VALUE: override a scenario value (repeatable; VALUE is YAML)");
  sub->add_option("--runs-dir", o->runs_dir, "folder for run folders")->capture_default_str();
  sub->add_option("--run-dir", o->run_dir, "write the run into exactly this (new or empty) folder");
  sub->add_option("--domain", o->domain, "DDS domain id (default: the scenario's, else chosen)");
  sub->add_flag("--no-plot", o->no_plot, "do not draw run.png");
  sub->add_flag("--quiet", o->quiet, "no progress lines");
  sub->add_flag("--verbose", o->verbose,
                "every node's output on the console too (always in <run>/logs/<node>.log; without it the "
                "console shows the nodes' warnings and errors)");
  return [o] { return run_launch(*o); };
}

}  // namespace ntvarm::cli
