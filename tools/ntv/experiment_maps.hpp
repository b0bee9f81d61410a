// `ntv experiment NAME --map` / `ntv experiment all --maps`: the stability maps of the thesis's robot laws
// (core experiments/stability_map.hpp) computed in process, written as JSON and a Markdown table, and drawn
// by scripts/plot_stability_maps.py.
#pragma once

#include <string>
#include <vector>

namespace ntvarm::cli {

struct ExperimentMapsOptions {
  std::string which;  // an experiment id (5.3 -> robot_mrac, 6.5.1 ... 7.5), slotine_li, or all
  std::string output = "runs/experiments";
  int per_octave = 2;  // rate grid points per factor 2 between 250 Hz and 20 kHz
  int jobs = 2;        // simulations run in parallel
  bool no_plot = false;
};

/// Writes OUTPUT/maps/<subject>.json for each subject, OUTPUT/maps/minimum_rates.md and the PNGs. Returns
/// 0, or 2 for an unknown name.
int run_experiment_maps(const ExperimentMapsOptions& options);

}  // namespace ntvarm::cli
