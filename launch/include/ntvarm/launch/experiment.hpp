// A thesis experiment: a family of runs (robot scenarios through the launcher, or the in-process plants of
// Chapter 5), the thesis's claims about them, and the figures that mirror the thesis's.
//
// experiments/<id>/experiment.yaml:
//   id: "6.5.2"
//   title: "Effect of the feedback gain K"
//   figures: ["Fig. 6.3"]
//   plot: step_family            # what scripts/plot_experiment.py draws: mrac_siso, step_family, tracking,
//                                # phase, estimates
//   kind: robot                  # robot | mrac_5_1 | mrac_5_4
//   scenario: step.yaml          # robot: the base scenario, in this folder
//   conditions:                  # the setting every claim is judged in, with its source (see below)
//     - {what: sampling rate, value: "500 Hz", source: implied, why: "6.4: '...'"}
//   settings:                    # robot, optional: every run in each setting (more overrides)
//     - {name: stated, label: "500 Hz, as stated", set: [], conditions: [...]}
//     - {name: reproducing, label: "5 kHz", set: ["dt=0.0002"], conditions: [...]}
//   runs:
//     - {label: "K = 10", set: ["controller.controllers[0].params.k=10"]}   # robot: scenario overrides
//     - {label: "experiment 1", which: 1, projection: true}                 # mrac_5_1
//     - {label: "with theta_g", with_theta_g: true}                          # mrac_5_4
//     # robot, optional: group (a plot grouping), initial_state_from: LABEL (start from the adaptive state
//     # that run saved: "training")
//   plot_options: {parameter_names: [..], true_parameters: [..], events: [{t: 3, label: ".."}]}  # figures
//   claims:
//     - text: "K = 10 is worse than K = 100"
//       setting: stated            # optional: judge only the runs of this setting
//       check: worse               # stable | bound | worse | less | estimate
//       runs: ["K = 10"]           # default: every run (of the setting)
//       than: "K = 100"            # worse / less: the run compared with
//       metric: max_abs_error      # max_abs_error | rms_error | torque_rms | max_abs_torque (after transient
//                                  # for errors); max over joints, or joint: J (1-based)
//       value: 0.04                # bound: metric <= value; stable: max_abs_error < value (default 10 rad)
//       factor: 1                  # worse: metric(run) > factor metric(than); less: the reverse
//       parameters: [5, 2.5]       # estimate: the true values of the estimated parameters ...
//       indices: [1, 2]            # ... at these 0-based entries of the estimate (default: 0, 1, ...)
//       tolerance: 0.01            # ... each within this relative error at the end
//       window: whole_run          # max_abs_error over the whole run instead of after the transient
//       conditions: [...]          # more (or replaced, by `what`) conditions for this claim
//       expected: holds            # holds | fails: what this repository measured, so a change is noticed
//       band: [0.038, 0.045]       # optional (required with expected: fails): the claim's figure must stay
//                                  # in [lo, hi] (.inf allowed), else the outcome is unexpected either way.
//                                  # The figure: bound/stable the worst metric, worse/less the ratio
//                                  # run / than, estimate the worst relative error.
//
// Conditions: {what, value, source, why}; source is stated (the thesis says so: why names where), implied
// (the thesis suggests it without saying it for this experiment: why quotes it), assumed (the thesis says
// nothing and this is the natural reading) or chosen (by us: why says why). A claim is judged under the
// experiment's conditions, those of its setting (of every setting when it has none) and its own; every claim
// must end up with a "sampling rate", a "law integration" and a "judging window".
//
// `ntv experiment ID` writes OUT/<id>/ with one run folder per run, summary.json (the claims and whether
// each holds) and the PNGs of scripts/plot_experiment.py.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "ntvarm/launch/launcher.hpp"

namespace ntvarm::launch {

struct Condition {
  std::string what, value, source, why;
};

struct ExperimentSetting {
  std::string name, label;
  std::vector<std::string> overrides;
  std::vector<Condition> conditions;
};

struct ExperimentRun {
  std::string label, group, initial_state_from;
  std::vector<std::string> overrides;  // robot
  int which = 1;                       // mrac_5_1
  bool projection = true;              // mrac_5_1
  bool with_theta_g = true;            // mrac_5_4
};

struct Claim {
  std::string text, setting, check, metric = "max_abs_error", than;
  std::vector<std::string> runs;
  int joint = 0;  // 0: every joint
  double value = 10.0, factor = 1.0, tolerance = 0.01;
  std::vector<double> parameters;
  std::vector<std::size_t> indices;  // estimate: which entries of the estimate (default 0, 1, ...)
  bool whole_run = false;            // window: whole_run
  std::vector<Condition> conditions;
  bool expected_to_hold = true;
  bool has_band = false;
  double band_low = 0.0, band_high = 0.0;
};

struct Experiment {
  std::string id, title, plot, kind, source, dir;
  std::vector<std::string> figures;
  std::string scenario;  // robot: absolute path
  std::vector<ExperimentSetting> settings;
  std::vector<ExperimentRun> runs;
  std::vector<Claim> claims;
  std::vector<Condition> conditions;
  YAML::Node plot_options;  // copied into experiment.json for the figures (parameter_names, events, ...)
};

/// Throws ScenarioError "file:line: key: what" for a malformed file (and checks every robot run's scenario
/// with its overrides, so a bad run is refused before the first one starts).
Experiment load_experiment(const std::string& path);

/// The conditions claim `index` is judged under (experiment, setting(s), claim; later ones replace earlier
/// ones of the same `what`).
std::vector<Condition> claim_conditions(const Experiment& experiment, std::size_t index);

struct ClaimOutcome {
  std::string text;
  bool holds = false;
  bool expected_to_hold = true;
  std::string measured;  // the figures the judgement used
  double figure = 0.0;   // what a band checks (see `band:` above); +inf for a diverged run
  bool in_band = true;   // true when the claim has no band
  bool as_expected() const { return holds == expected_to_hold && in_band; }
};

struct ExperimentOutcome {
  std::string dir;
  std::vector<ClaimOutcome> claims;
  bool runs_completed = true;  // every run's node set completed
  double wall_time_s = 0.0;
  bool as_expected() const;
};

struct ExperimentOptions {
  std::string output_dir = "runs/experiments";
  LaunchOptions launch;  // bin_dir, print, stop_requested (run_dir and runs_dir are set per run)
};

ExperimentOutcome run_experiment(const Experiment& experiment, const ExperimentOptions& options);

}  // namespace ntvarm::launch
