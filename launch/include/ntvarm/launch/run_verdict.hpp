// Whether a finished run succeeded: the nodes ending well is not enough. A run succeeded only when the plant
// ran every step, the reference and the state stayed finite, the plant never fell back to its safe hold, it
// rejected no command of the source it was driven by, and the tracking metrics are finite numbers.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ntvarm/launch/run_metrics.hpp"
#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {

/// Every reason the run failed, joined by "; " (empty: it succeeded). `metrics` is empty when the plant log
/// could not be read (`metrics_error` says why); `plant` is the plant's summary (null when it wrote none).
std::string run_failure(const Scenario& s, const std::optional<TrackingMetrics>& metrics,
                        const std::string& metrics_error, const nlohmann::json& plant);

}  // namespace ntvarm::launch
