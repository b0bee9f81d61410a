// Tracking metrics of a finished run, from the plant's step log (plant.csv: step, t, q*, qd*, q_true*,
// qd_true*, tau*, hold) and the reference the controller tracked.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/trajectory/trajectory.hpp"

namespace ntvarm::launch {

struct TrackingMetrics {
  std::size_t samples = 0;                      // rows of the log
  double transient = 0.0;                       // errors are taken for t >= transient
  std::vector<double> max_abs_error;            // per joint, |q_d - q_true| after the transient [rad]
  std::vector<double> max_abs_error_whole_run;  // per joint, the same from t = 0
  std::vector<double> rms_error;                // per joint, after the transient
  std::vector<double> torque_rms;               // per joint, the whole run [N m]
  std::vector<double> max_abs_torque;           // per joint, the whole run
  std::size_t hold_steps = 0;                   // steps under the plant's safe hold
  bool finite = true;                           // every logged value finite
  double final_time = 0.0;
  std::vector<std::uint64_t> steps;  // of every row, for the reference file
  std::vector<double> times;
};

/// Throws std::runtime_error naming the file for a missing or malformed log, or one whose joint count
/// differs from the reference's.
TrackingMetrics tracking_metrics(const std::string& plant_csv, const Trajectory& reference, double transient);

/// reference.csv (step, t, q_d1.., qd_d1..) at the logged steps, so plots need not know the trajectory.
void write_reference_csv(const TrackingMetrics& metrics, const Trajectory& reference,
                         const std::string& path);

}  // namespace ntvarm::launch
