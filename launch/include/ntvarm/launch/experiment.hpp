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
//   settings:                    # robot, optional: every run in each setting (more overrides)
//     - {name: stated, label: "500 Hz, as stated", set: []}
//     - {name: reproducing, label: "5 kHz", set: ["dt=0.0002"]}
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
//       factor: 1                  # worse: metric(run) > factor * metric(than); less: metric(run) <
//       metric(than) parameters: [5, 2.5]       # estimate: the true values of the estimated parameters ...
//       indices: [1, 2]            # ... at these 0-based entries of the estimate (default: 0, 1, ...)
//       tolerance: 0.01            # ... each within this relative error at the end
//       expected: holds            # holds | fails: what this repository measured, so a change is noticed
//
// `ntv experiment ID` writes OUT/<id>/ with one run folder per run, summary.json (the claims and whether
// each holds) and the PNGs of scripts/plot_experiment.py.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "ntvarm/launch/launcher.hpp"

namespace ntvarm::launch {

struct ExperimentSetting {
  std::string name, label;
  std::vector<std::string> overrides;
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
  bool expected_to_hold = true;
};

struct Experiment {
  std::string id, title, plot, kind, source, dir;
  std::vector<std::string> figures;
  std::string scenario;  // robot: absolute path
  std::vector<ExperimentSetting> settings;
  std::vector<ExperimentRun> runs;
  std::vector<Claim> claims;
  YAML::Node plot_options;  // copied into experiment.json for the figures (parameter_names, events, ...)
};

/// Throws ScenarioError "file:line: key: what" for a malformed file (and checks every robot run's scenario
/// with its overrides, so a bad run is refused before the first one starts).
Experiment load_experiment(const std::string& path);

struct ClaimOutcome {
  std::string text;
  bool holds = false;
  bool expected_to_hold = true;
  std::string measured;  // the figures the judgement used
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
