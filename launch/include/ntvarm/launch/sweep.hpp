// A sweep: one base scenario run at every point of a grid of scenario values, each point its own node set and
// run folder, the metrics of every run collected into one table (docs/sweeps.md has the file format).
//
//   name: gains                       # the sweep's name (default: the file's stem)
//   title: "PD gains"                 # optional, for figures and reports
//   scenario: ../league/tracking.yaml # the base scenario, relative to this file
//   set: ["duration=1"]               # overrides applied to every point (as `ntv launch --set`)
//   axes:                             # the grid: every combination, the first axis varying slowest
//     - {name: kp, path: "controller.controllers[0].params.kp", values: [100, 400]}
//     - {name: kv, path: "controller.controllers[0].params.kv", linear: {from: 10, to: 40, count: 4}}
//     - {name: dt, path: dt, log: {from: 1e-4, to: 1e-3, count: 3}}
//     - name: law                     # labelled override sets
//       cases: [{name: pd, set: ["..."]}, {name: ct, label: "computed torque", set: ["..."]}]
//   seeds: 3                          # or [1, 7]: repeat every point with these scenario seeds (last axis)
//   metrics:                          # key paths into each run's summary.json
//     - {name: e_max, path: tracking.max_abs_error, reduce: max}   # reduce a list: max | min | mean | sum
//     - tracking.rms_error[1]                                      # name = path
//   plots: [{metric: e_max, x: kp, y: kv}, {metric: e_max, x: kv}]  # heat map (x and y) or curves (x only)
//   executor: local                   # local | slurm
//   concurrency: 0                    # local: points at once (0: one per core)
//   slurm: {partition: debug, cpus_per_task: 1, time: "00:10:00", options: ["--mem=500M"]}
//
// Output folder: sweep.json (the expanded grid), points/NNNN/{point.json, point.log, run/} (run/ is the
// launcher's run folder), sweep.csv (one row per point: point, the axis values, the metrics, status, error,
// run) and the figures of scripts/plot_sweep.py.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ntvarm::launch {

struct SweepAxis {
  enum class Kind { values, linear, log, cases, seeds };
  std::string name;
  Kind kind = Kind::values;
  std::string path;                                 // the scenario key (empty for cases)
  std::vector<std::string> values;                  // the value of each step as YAML text (cases: the names)
  std::vector<std::string> labels;                  // cases: the human labels (default: the names)
  std::vector<std::vector<std::string>> case_sets;  // cases: the overrides of each case
};

struct SweepMetric {
  std::string name, path;
  std::string reduce;  // empty: the value as it is; max | min | mean | sum over a list
};

struct SweepPlot {
  std::string metric, x, y;  // y empty: curves over x
};

struct SlurmOptions {
  std::string partition, time;
  int cpus_per_task = 1;
  std::vector<std::string> options;  // more sbatch options, as given
};

struct Sweep {
  std::string name, title, source;
  std::string scenario;  // absolute path of the base scenario
  std::vector<std::string> set;
  std::vector<SweepAxis> axes;
  std::vector<SweepMetric> metrics;
  std::vector<SweepPlot> plots;
  std::string executor = "local";
  int concurrency = 0;
  SlurmOptions slurm;
};

/// Throws YamlError "file:line: key: what" for a malformed sweep file. Axis values are not checked against
/// the scenario here: a bad value is the failure of its point, not of the sweep.
Sweep parse_sweep(const std::string& text, const std::string& source, const std::string& base_dir);
Sweep load_sweep(const std::string& path);

struct SweepPoint {
  std::size_t id = 0;
  std::vector<std::string> values;     // per axis: the value (cases: the case name)
  std::vector<std::string> overrides;  // the sweep's `set`, then each axis's
};

/// Every point of the grid, row-major (the first axis varies slowest); ids 0..N-1 in that order.
std::size_t point_count(const Sweep& sweep);
SweepPoint sweep_point(const Sweep& sweep, std::size_t id);
std::vector<SweepPoint> sweep_points(const Sweep& sweep);

/// "0042": the point's folder name under points/.
std::string point_folder(std::size_t id);

/// FNV-1a of the base scenario's text: a point done against another base scenario is not done.
std::string scenario_digest(const std::string& scenario_path);

/// The value at a key path ("tracking.max_abs_error[1]") of a JSON document, null when absent.
nlohmann::json value_at(const nlohmann::json& document, const std::string& path);
/// A metric's cell: a number, a string, or null (absent, not finite, or a list that does not reduce).
nlohmann::json metric_value(const nlohmann::json& summary, const SweepMetric& metric);

// How a point ended. ok: the run's summary.json says success; failed: it ran and says not (error: its
// `failure`); refused: the scenario with the point's values was refused before the run (a bad axis value);
// error: the point's process died without a result. Points without a result are `missing` in sweep.csv.
struct PointRecord {
  std::size_t id = 0;
  std::string status, error;
  std::vector<std::string> overrides;
  std::string digest;
  double wall_time_s = 0.0;
};

nlohmann::json to_json(const PointRecord& record);
/// Null when the document is not a point record.
std::optional<PointRecord> point_record_from_json(const nlohmann::json& document);

/// Whether the point folder holds a final result for exactly this point: a point.json of the same overrides
/// and base scenario with status ok, failed or refused, and for ok and failed a summary.json in run/ that
/// parses and agrees with the status. Anything else is run again.
bool point_done(const std::string& point_dir, const SweepPoint& point, const std::string& digest);

/// The expanded sweep for sweep.json (and scripts/plot_sweep.py).
nlohmann::json sweep_description(const Sweep& sweep);

/// One CSV field: quoted when it holds a comma, quote or line break.
std::string csv_field(const std::string& text);
/// A cell's text: numbers in their shortest round-trip form.
std::string csv_cell(const nlohmann::json& value);

/// sweep.csv: the header and one row per point, from the point folders under `output_dir`.
std::string sweep_csv(const Sweep& sweep, const std::string& output_dir);

}  // namespace ntvarm::launch
