// The simulation study of the thesis's Section 6.5: the performance-based adaptive controller (6.12-6.13,
// 6.29-6.30) on the two-link arm of Appendix A, in process (analytic plant, no DDS, no Bullet).
//
// Plant: builtin_robot("thesis2link"), integrated by RK4 with the torque held over each control period
// (plant_substeps RK4 steps per period). The payload change of 6.5.4 swaps the model for
// thesis_two_link(0.7, 0.5, 10, 10) at the given time, keeping the state. Measurement noise (6.5.5): every
// control sample the controller sees q + n_p and q' + n_v with all channels independent, uniform on
// [-a, a] (std::mt19937_64 seeded per scenario, std::uniform_real_distribution), a new draw per sample.
//
// Two configurations of the whole study (section_6_5_scenarios):
//  - literal: the stated setting where the thesis states it: 500 Hz (stated for 6.5.3-6.5.5, implied by 6.4
//    for 6.5.1-6.5.2), torque held between samples, the law integrated by previous-sample Euler (an assumed
//    reading, control/adaptive_law_integration.hpp), no normalization, no torque limit.
//  - reproducing: the nearest setting found that gives the thesis's results: the same law and gains,
//    control rate 5 kHz instead of 500 Hz (the plant still integrated with 10 RK4 steps per period, the
//    noise still drawn at 500 Hz). Section 6.4 itself says "a smaller alpha requires a higher sampling rate".
//  - normalized_500hz: an alternative at the thesis's 500 Hz: the gradient of (6.13) normalized by
//    1 + |zeta|^2/100^2 (PerformanceAdaptiveParams::zeta_reference = 100); a change of the law.
// Measured figures of all three are in the report of the study and in tests/control_adaptive.
// What the literal setting gives (500 Hz): the step diverges within 30 ms for 1/alpha_m = 1/alpha_v >= 1;
// the fast sine (f = 2) diverges at t = 0.75 s; everything else is stable. Every deviation of a scenario
// from the stated setting is written in Section65Scenario::deviation.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "ntvarm/control/performance_adaptive.hpp"
#include "ntvarm/experiments/robot_loop.hpp"

namespace ntvarm::experiments {

struct Section65Scenario {
  std::string name;       // e.g. "6.5.1 1/alpha=10 [literal]"
  std::string section;    // "6.5.1" ... "6.5.5"
  std::string deviation;  // empty for the stated setting, else what differs from it and why
  PerformanceAdaptiveParams controller;
  DesiredPath path = DesiredPath::sine;
  double step_target = 0.25 * 3.14159265358979323846;  // 45 degrees, both joints
  double frequency = 0.5;
  double duration = 6.0;         // [s]
  double control_rate = 500.0;   // [Hz] (the thesis's sampling rate)
  int plant_substeps = 10;       // RK4 steps of the plant per control period
  double noise_amplitude = 0.0;  // [rad] and [rad/s]
  // A new noise draw every 1/noise_sample_rate s, held in between: at a control rate above the thesis's
  // 500 Hz the noise keeps the thesis's spectrum instead of becoming whiter (and easier to average out).
  double noise_sample_rate = 500.0;  // [Hz], at most control_rate
  std::uint64_t seed = 1;
  double payload_change_time = std::numeric_limits<double>::infinity();
  double payload_mass_after = 10.0;  // m2 [kg] after the change
  double transient_end = 2.0;        // [s] errors before this are not judged
  double divergence_error = 10.0;    // [rad]: |e_i| beyond this (or non-finite) ends the run as unstable
  std::size_t record_every = 1;      // keep every k-th control sample in the time series
};

struct Section65Summary {
  bool stable = false;
  double divergence_time = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd max_abs_error_after_transient;  // per joint, t >= transient_end (true, noise-free error)
  Eigen::VectorXd max_abs_error;                  // per joint, whole run
  Eigen::VectorXd torque_rms;                     // per joint, applied torque, whole run
  Eigen::VectorXd torque_max;                     // per joint, max |tau|, whole run
  Eigen::VectorXd torque_rms_after_transient;     // per joint, t >= transient_end
  double final_adaptive_norm = 0.0;               // |A|_F at the end
};

struct Section65Run {
  Section65Scenario scenario;
  // Columns of equal length, first "time"; then q_i, q_desired_i, error_i (= q - q_d, noise-free), tau_i,
  // q_measured_i, A_norm.
  std::vector<std::string> column_names;
  std::vector<std::vector<double>> columns;
  Section65Summary summary;

  const std::string& name() const { return scenario.name; }
  std::size_t size() const { return columns.empty() ? 0 : columns.front().size(); }
  /// Throws std::out_of_range naming the column if it does not exist.
  const std::vector<double>& column(std::string_view column_name) const;
};

/// One closed-loop simulation. Throws std::invalid_argument for bad scenario values (non-positive rate,
/// duration or substeps, negative noise, ...); a diverging loop is a result (summary.stable = false).
Section65Run simulate_section_6_5(const Section65Scenario& scenario);

/// The stated controller of 6.5.1: K = k_gain I, Lambda = 20 I, alpha_m = alpha_v = 1/inverse_alpha,
/// alpha_g = 0.0025, sigma = |q'|.
PerformanceAdaptiveParams section_6_5_step_controller(double inverse_alpha, double k_gain);
/// The stated controller of 6.5.3-6.5.5: as 6.5.1 with K = 30 I and alpha_m = alpha_v = 0.1 + 100
/// exp(-t/0.1); sigma = sigma_0 + |q'| (sigma_0 = 0.001 with noise, 6.5.5).
PerformanceAdaptiveParams section_6_5_tracking_controller(double sigma_0);

enum class Section65Setting { literal, reproducing, normalized_500hz };
std::string to_string(Section65Setting setting);

/// Every scenario of 6.5.1-6.5.5 in the given configuration (18 runs: 5 alpha values, 4 K values,
/// 2 speeds, 1 payload change, 2 noisy speeds).
std::vector<Section65Scenario> section_6_5_scenarios(Section65Setting setting);

/// Runs section_6_5_scenarios(setting); `only_section` ("6.5.3", ...) keeps the scenarios of one
/// subsection (empty: all); throws std::invalid_argument for a subsection that has no scenario.
std::vector<Section65Run> run_section_6_5(Section65Setting setting, const std::string& only_section = "");

}  // namespace ntvarm::experiments
