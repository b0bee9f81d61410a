// Where the thesis's laws stop working: for each robot experiment (6.5.1-6.5.5, 7.5) and the robot MRAC
// (5.3) and Slotine-Li laws, whether the experiment's claim holds at a given sampling rate, discretization of
// the adaptive law and state delay, from in-process runs (experiments/robot_loop.hpp). Pure: the callers
// write the results and draw them (tools/ntv, scripts/plot_stability_maps.py).
//
// The claim of each subject (the runs it needs in brackets) is that of its experiment file:
//  6.5.1      every step response of 1/alpha_m = 1/alpha_v in {10, 2, 1, 0.5, 0.1} stays below the 45 degree
//             step after 1 s [5 steps of 3 s]; with `inverse_alpha` set, that one value only
//  6.5.2      K = 30, 60, 100 stable, K = 10 worse than K = 100 (max |e| after 1 s) and K = 30 worse than
//             K = 60 (RMS error) at 1/alpha = 0.5 (our choice) or `inverse_alpha` [4 steps of 3 s]
//  6.5.3      |e| < 0.1 rad after 2 s for f = 0.5 and f = 2 [2 runs of 6 s]; with `frequency`, that one
//  6.5.4      f = 0.5, m2 5 -> 10 kg at t = 2 s: |e| < 0.1 after 2 s and above the constant-load run [2 x 6
//  s] 6.5.5      noise +-0.1 on every channel, 1 - cos(f pi t), f = 0.5 and 2: |e| < 1 after 2 s [2 x 8 s]
//  7.5        self-tuning computed torque, RLS every 10 steps used 1 step later: m2 and m2 c2x within 1 % at
//             8 s and |e2| < 1e-3 after 3 s [1 run of 8 s]; its law has no adaptive ODE (the estimator is
//             discrete), so the discretization does not apply
//  robot_mrac (5.27) of Section 5.3, task 1 (untrained), q_d = 1 - cos(pi t): |e| <= 0.25 rad over the whole
//             10 s task [1 run]
//  slotine_li (4.16)-(4.17), the league's gains (K = 30, Lambda = 20, Gamma = I, the model's parameters as
//             the start), q_d = 1 + sin(pi t): stable as the league judges it, |e| < 1 rad after 2 s
//             [1 run of 6 s] (it settles at ~0.18 rad from 1 kHz on, so a 0.1 rad bound fails at any rate)
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ntvarm/control/adaptive_law_integration.hpp"

namespace ntvarm::experiments {

struct MapSubject {
  std::string id;                   // "6.5.1", ..., "7.5", "robot_mrac", "slotine_li"
  std::string claim;                // the claim judged, in words
  double thesis_rate = 0;           // [Hz] the thesis's rate for it; 0 when it states none
  std::string rate_source;          // "stated", "implied", "none" (and where)
  bool has_discretizations = true;  // false: the law has no adaptive ODE (7.5)
};

/// Every subject, in the order of the table.
const std::vector<MapSubject>& map_subjects();
/// Throws std::invalid_argument naming the known ids.
const MapSubject& map_subject(const std::string& id);

struct MapPoint {
  double rate = 500.0;  // [Hz]
  AdaptiveLawIntegration integration = AdaptiveLawIntegration::previous_sample_euler;
  int state_delay_steps = 0;
  std::optional<double> inverse_alpha;  // 6.5.1, 6.5.2
  std::optional<double> frequency;      // 6.5.3
};

struct ClaimCheck {
  bool holds = false;
  // The claim's figure: the worst max |e| after the transient over the subject's runs [rad] (+inf when one
  // diverged); for 7.5 the larger of the worst relative estimate error / 0.01 and |e2| / 1e-3 (<= 1: holds).
  double figure = std::numeric_limits<double>::infinity();
  double whole_run_figure = std::numeric_limits<double>::infinity();      // the same over the whole run
  double earliest_divergence = std::numeric_limits<double>::quiet_NaN();  // [s], NaN if none diverged
};

/// Runs the subject's simulations at one point and judges its claim.
ClaimCheck check_claim(const std::string& subject, const MapPoint& point);

/// n_per_octave points per factor 2 from `low`, up to and including `high` (250 Hz - 20 kHz by default:
/// 250, 354, 500, ..., 16000, 20000 for 2 per octave).
std::vector<double> log_rate_grid(double low = 250.0, double high = 20000.0, int per_octave = 2);

struct RateScan {
  std::string subject;
  AdaptiveLawIntegration integration = AdaptiveLawIntegration::previous_sample_euler;
  std::vector<double> rates;
  std::vector<ClaimCheck> checks;  // one per rate
  // The lowest grid rate from which the claim holds at every higher grid rate; NaN if it fails at the top.
  double minimum_rate = std::numeric_limits<double>::quiet_NaN();
  // Whether a rate below minimum_rate also holds (a window of success below a failure).
  bool holds_below_minimum = false;
};

/// The claim at every rate of the grid for one discretization (and delay).
RateScan scan_rates(const std::string& subject, AdaptiveLawIntegration integration,
                    const std::vector<double>& rates, int state_delay_steps = 0);

/// minimum_rate of RateScan from checks made elsewhere (one per rate, rates ascending).
double minimum_rate(const std::vector<double>& rates, const std::vector<ClaimCheck>& checks,
                    bool* holds_below_minimum = nullptr);

struct StabilityMap {
  std::string subject;
  std::string y_name;  // "1/alpha", "f [Hz]", "state delay [steps]"
  AdaptiveLawIntegration integration = AdaptiveLawIntegration::previous_sample_euler;
  std::vector<double> rates, ys;
  std::vector<std::vector<ClaimCheck>> cells;  // [y][rate]
  std::vector<double> thesis_ys;               // the thesis's values of y (marked in the figure)
  double thesis_rate = 0.0;
};

/// 6.5.1 (the step of that value alone) or 6.5.2 (the K family at that value): one row per
/// 1/alpha_m = 1/alpha_v.
StabilityMap map_rate_inverse_alpha(const std::string& subject, const std::vector<double>& rates,
                                    const std::vector<double>& inverse_alphas,
                                    AdaptiveLawIntegration integration);
/// 6.5.3: one row per trajectory frequency f of q_d = 1 + sin(2 pi f t).
StabilityMap map_rate_frequency(const std::vector<double>& rates, const std::vector<double>& frequencies,
                                AdaptiveLawIntegration integration);
/// Any subject: one row per state delay in control steps.
StabilityMap map_rate_delay(const std::string& subject, const std::vector<double>& rates,
                            const std::vector<int>& delays, AdaptiveLawIntegration integration);

}  // namespace ntvarm::experiments
