// Running a sweep's points. Every point runs in a process of its own (`ntv sweep --output DIR --point I`,
// which calls run_point), with its own DDS domain and run folder. The executors only decide where those
// processes run: `local` keeps N of them going on this machine, `slurm` submits them as one job array.
// Both skip the points already done (point_done), so a rerun resumes.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ntvarm/launch/sweep.hpp"

namespace ntvarm::launch {

struct SweepRunOptions {
  std::string output_dir;     // the sweep's folder
  std::string ntv;            // the ntv binary that runs a point
  int concurrency = 0;        // local: points at once (0: the sweep's, else one per usable CPU)
  bool rerun_failed = false;  // also run again the points that failed or were refused
  bool wait = true;           // slurm: wait for the array to end and gather (else submit and return)
  std::function<void(const std::string&)> print;  // progress lines (default: stderr)
  std::function<bool()> stop_requested;           // polled (default: never)
};

struct SweepOutcome {
  std::size_t points = 0, ran = 0, skipped = 0;
  std::size_t ok = 0, failed = 0, refused = 0, error = 0, missing = 0;
  std::string csv_path;
  double wall_time_s = 0.0;
  bool stopped = false;
};

/// Writes output_dir/sweep.json (the expanded grid the point processes read).
void write_sweep_description(const Sweep& sweep, const std::string& output_dir);

/// One point, in this process: reads output_dir/sweep.json, runs point `id` into points/NNNN/run with a
/// domain no other process holds, and writes points/NNNN/point.json. Returns 0 when the point has a result
/// (ok, failed or refused), 1 when it was stopped (no point.json: it runs again on resume), 2 for bad use.
int run_point(const std::string& output_dir, std::size_t id, const std::string& bin_dir,
              const std::function<bool()>& stop_requested);

/// The points to run: those not done (and with rerun_failed, those failed or refused too).
std::vector<std::size_t> points_to_run(const Sweep& sweep, const std::string& output_dir, bool rerun_failed);

SweepOutcome run_sweep_local(const Sweep& sweep, const SweepRunOptions& options);
SweepOutcome run_sweep_slurm(const Sweep& sweep, const SweepRunOptions& options);

/// Writes sweep.csv from the point folders and counts the statuses.
SweepOutcome gather_sweep(const Sweep& sweep, const std::string& output_dir);

/// "0-3,7,9-11": the indices for sbatch --array.
std::string array_ranges(const std::vector<std::size_t>& sorted_ids);

}  // namespace ntvarm::launch
