// Judging a thesis claim (an experiment's `claims:` entry) against the summaries of its runs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ntvarm/launch/experiment.hpp"

namespace ntvarm::launch {

struct RunResult {
  std::string label;       // the run's label in the experiment file
  std::string setting;     // the setting's name ("" when the experiment has none)
  nlohmann::json summary;  // the run's summary.json (null when the run wrote none)
};

/// A run that diverged (non-finite metric, commands refused by the plant, no summary) counts as unbounded.
ClaimOutcome judge(const Claim& claim, const std::vector<RunResult>& runs);

}  // namespace ntvarm::launch
