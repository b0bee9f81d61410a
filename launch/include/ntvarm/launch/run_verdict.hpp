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

/// Whether something timing-dependent changed what the run computed: always in realtime; in lockstep when the
/// plant stepped on without a step's command (a lockstep timeout: it applied the previous torque again, or
/// its hold) or the controller went on without an awaited estimate. `plant` and `controller` are the nodes'
/// summaries (null when they wrote none).
bool run_timing_dependent(const Scenario& s, const nlohmann::json& plant, const nlohmann::json& controller);

}  // namespace ntvarm::launch
