#include "ntvarm/launch/run_verdict.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "ntvarm/controller/node_config.hpp"

namespace ntvarm::launch {
namespace {

using nlohmann::json;

std::uint64_t count(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) return 0;
  if (it->is_number_unsigned()) return it->get<std::uint64_t>();
  if (it->is_number_integer() && it->get<std::int64_t>() > 0)
    return static_cast<std::uint64_t>(it->get<std::int64_t>());
  return 0;
}

bool all_finite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

std::string seconds(double t) {
  std::ostringstream s;
  s << t;
  return s.str();
}

}  // namespace

std::string run_failure(const Scenario& s, const std::optional<TrackingMetrics>& metrics,
                        const std::string& metrics_error, const json& plant) {
  std::vector<std::string> reasons;
  const std::uint64_t expected = s.steps();
  if (!plant.is_object()) {
    reasons.push_back("the plant wrote no summary");
  } else {
    if (const auto it = plant.find("diverged_at_step"); it != plant.end() && it->is_number()) {
      reasons.push_back("the simulation diverged: the arm's state was not finite after step " +
                        std::to_string(it->get<std::uint64_t>()));
    }
    // Lockstep: a step's command did not come and the plant stopped (its source gone, or the wait limit).
    if (const auto it = plant.find("lockstep_failure");
        it != plant.end() && it->is_string() && !it->get<std::string>().empty()) {
      reasons.push_back("lockstep: " + it->get<std::string>());
    }
    const std::uint64_t steps = count(plant, "steps");
    if (steps != expected) {
      reasons.push_back("the run did not complete: the plant ran " + std::to_string(steps) + " of " +
                        std::to_string(expected) + " steps");
    }
    // Lockstep waits for each step's command while its source lives; a step that went on without it (the
    // source was gone, or its answer was refused) is not the run the scenario describes.
    if (const std::uint64_t missed = count(plant, "missed_periods"); s.lockstep && missed > 0) {
      reasons.push_back("lockstep: the plant stepped " + std::to_string(missed) + " time" +
                        (missed == 1 ? "" : "s") +
                        " without the step's command (its source was gone, or its command was refused)");
    }
    if (const std::uint64_t holds = count(plant, "hold_engagements"); holds > 0) {
      reasons.push_back("the plant's safe hold engaged " + std::to_string(holds) + " time" +
                        (holds == 1 ? "" : "s") + " (no valid command for hold_after periods)");
    }
    if (const std::uint64_t n = count(plant, "rejoin_timeouts"); n > 0) {
      reasons.push_back("a restarted node did not rejoin the lockstep loop at its fault step (" +
                        std::to_string(n) + " time" + (n == 1 ? "" : "s") + ")");
    }
    // bad_size, not_finite and out_of_limits are judged only for the selected source (the gate refuses any
    // other source first, as wrong_source); those are commands the loop itself produced and the arm refused.
    if (const auto it = plant.find("rejected"); it != plant.end() && it->is_object()) {
      std::uint64_t total = 0;
      std::string which;
      for (const char* reason : {"bad_size", "not_finite", "out_of_limits"}) {
        if (const std::uint64_t n = count(*it, reason); n > 0) {
          total += n;
          which += (which.empty() ? "" : ", ") + std::string(reason) + " " + std::to_string(n);
        }
      }
      if (total > 0) {
        reasons.push_back(std::to_string(total) + " command" + (total == 1 ? "" : "s") +
                          " of the active source rejected (" + which + ")");
      }
    }
  }
  if (!metrics) {
    reasons.push_back("no tracking metrics: " + metrics_error);
  } else {
    const TrackingMetrics& m = *metrics;
    if (!m.finite) reasons.push_back("the state or the applied torque became non-finite");
    const JointwiseTrajectory reference = controller::make_trajectory(s.controller.trajectory, s.model.dof());
    for (double t : m.times) {
      const TrajectoryPoint p = reference.at(t);
      if (!p.q.allFinite() || !p.qd.allFinite()) {
        reasons.push_back("the reference is not finite at t = " + seconds(t) + " s");
        break;
      }
    }
    if (!all_finite(m.max_abs_error) || !all_finite(m.rms_error) || !all_finite(m.torque_rms) ||
        !all_finite(m.max_abs_torque)) {
      reasons.push_back("the tracking metrics are not finite");
    }
  }
  std::string out;
  for (const std::string& r : reasons) out += (out.empty() ? "" : "; ") + r;
  return out;
}

bool run_timing_dependent(const Scenario& s, const json& plant, const json& controller) {
  if (!s.lockstep || !plant.is_object() || count(plant, "missed_periods") > 0) return true;
  return controller.is_object() && controller.value("timing_dependent", false);
}

}  // namespace ntvarm::launch
