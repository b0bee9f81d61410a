// ntv sweep FILE [--output DIR] [--executor local|slurm] [-j N] [--rerun-failed] [--fresh] [--no-plot]
//                [--no-wait] [--gather]
// ntv sweep --output DIR --point I
// Runs a base scenario at every point of a grid (the sweep file: launch/include/ntvarm/launch/sweep.hpp,
// docs/sweeps.md), each point its own node set, and writes DIR/sweep.csv and the figures of
// scripts/plot_sweep.py. A rerun skips the points already done. --point runs one point of the sweep whose
// sweep.json is in DIR: what the executors start (locally, or as a Slurm array task).
// Exit code 0: every point has a result and sweep.csv is complete (failed points included); 1: points are
// missing (stopped, or a point's process died); 2: the sweep file was refused.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/launch/sweep_run.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {
namespace {

namespace fs = std::filesystem;

struct SweepVerbOptions {
  std::string file, output, executor;
  int concurrency = 0;
  long point = -1;
  bool rerun_failed = false, fresh = false, no_plot = false, no_wait = false, gather = false;
};

int run_sweep(const SweepVerbOptions& o) {
  StopFlag& stop = StopFlag::process();
  if (o.point >= 0) {
    if (o.output.empty()) {
      std::cerr << "ntv sweep: --point needs --output (the sweep's folder)\n";
      return 2;
    }
    return launch::run_point(o.output, static_cast<std::size_t>(o.point), executable_dir(),
                             [&stop] { return stop.requested(); });
  }
  if (o.file.empty()) {
    std::cerr << "ntv sweep: give a sweep file\n";
    return 2;
  }
  launch::Sweep sweep;
  try {
    sweep = launch::load_sweep(o.file);
  } catch (const std::exception& e) {
    std::cerr << "ntv sweep: sweep file refused: " << e.what() << "\n";
    return 2;
  }
  launch::SweepRunOptions ro;
  ro.output_dir = o.output.empty() ? "runs/sweeps/" + sweep.name : o.output;
  ro.ntv = executable_dir() + "/ntv";
  ro.concurrency = o.concurrency;
  ro.rerun_failed = o.rerun_failed;
  ro.wait = !o.no_wait;
  ro.stop_requested = [&stop] { return stop.requested(); };
  if (o.fresh) fs::remove_all(fs::path(ro.output_dir) / "points");
  const std::string executor = o.executor.empty() ? sweep.executor : o.executor;
  launch::SweepOutcome out;
  if (o.gather) {
    out = launch::gather_sweep(sweep, ro.output_dir);
  } else if (executor == "slurm") {
    out = launch::run_sweep_slurm(sweep, ro);
    if (o.no_wait) return 0;
  } else {
    out = launch::run_sweep_local(sweep, ro);
  }
  if (!o.no_plot && out.ok + out.failed > 0) {
    const std::string cmd = "/usr/bin/python3 '" + std::string(NTVARM_SOURCE_DIR) +
                            "/scripts/plot_sweep.py' '" + ro.output_dir + "' >/dev/null";
    if (std::system(cmd.c_str()) != 0) std::cerr << "ntv sweep: plotting failed (" << cmd << ")\n";
  }
  std::fprintf(stderr,
               "ntv sweep: %zu points: %zu ok, %zu failed, %zu refused, %zu error, %zu missing (%zu ran, %zu "
               "skipped as done, %.1f s)\n",
               out.points, out.ok, out.failed, out.refused, out.error, out.missing, out.ran, out.skipped,
               out.wall_time_s);
  std::printf("%s\n", out.csv_path.c_str());
  return out.missing == 0 && out.error == 0 && !out.stopped ? 0 : 1;
}

}  // namespace

Run add_sweep_verb(CLI::App& app) {
  auto o = std::make_shared<SweepVerbOptions>();
  CLI::App* sub =
      app.add_subcommand("sweep", "run a scenario over a grid of values (a sweep file): sweep.csv");
  sub->add_option("file", o->file, "sweep YAML file")->check(CLI::ExistingFile);
  sub->add_option("--output", o->output, "the sweep's folder (default: runs/sweeps/<name>)");
  sub->add_option("--executor", o->executor, "local or slurm (default: the file's, else local)")
      ->check(CLI::IsMember({"local", "slurm"}));
  sub->add_option("-j,--concurrency", o->concurrency, "local: points at once (default: one per CPU)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--rerun-failed", o->rerun_failed, "run the failed and refused points again too");
  sub->add_flag("--fresh", o->fresh, "forget every earlier result in the folder");
  sub->add_flag("--no-plot", o->no_plot, "do not draw the figures");
  sub->add_flag("--no-wait", o->no_wait, "slurm: submit the array and return (then --gather)");
  sub->add_flag("--gather", o->gather, "only write sweep.csv (and figures) from the results there are");
  sub->add_option("--point", o->point, "run only this point of the sweep in --output (what executors start)")
      ->check(CLI::NonNegativeNumber);
  return [o] { return run_sweep(*o); };
}

}  // namespace ntvarm::cli
