// The in-process simulation experiments of Chapter 5 (Sections 5.1 and 5.4) as functions returning time
// series (MracRun) and a summary judged against the thesis's claim.
#pragma once

#include <optional>

#include "ntvarm/mrac/mrac_run.hpp"
#include "ntvarm/mrac/relative_degree_one_mrac.hpp"
#include "ntvarm/mrac/siso_closed_loop.hpp"

namespace ntvarm::mrac {

/// Section 5.1: law (5.4)/(5.8), sigma = 1, alpha = 0.001, all initial parameters 0, model
/// y_m' + 10 y_m = 20(1 - cos pi t). Claim: |e| < 0.04 after the transient (about 2 % of the model output).
struct Experiment51Options {
  // RK4 step 1e-4 s: the adaptive loop (e, theta) oscillates at up to sqrt(|omega|^2 p^2 / alpha) ~ 5e3 rad/s,
  // beyond RK4's stability limit (|h lambda| < 2.8 on the imaginary axis) at 1e-3 s; see tests/mrac.
  SimulationOptions simulation{10.0, 1e-4, 10, 1e6};
  double sigma = 1.0;
  double alpha = 0.001;
  bool projection = true;        // deviation, see first_order_ntv_mrac.hpp
  std::optional<double> b_min;   // default: the plant's known bound (1/3 in experiment 1, 1 in experiment 2)
  // Judged window starts at 2 s: the sigma-leakage time constant is 1/sigma = 1 s, so by 2 s the start-up
  // adaptation (theta from 0) has settled to its periodic regime; the model's own time constant is 0.1 s.
  double transient_end = 2.0;
  double claimed_bound = 0.04;
};

/// which = 1: x'(2 + cos v) + 5x - (1 + cos v)(2 + cos v) = u, v' = x.
/// which = 2: (s^2 - 0.6|y| s + 0.2|y| sin 4t) y = [s(2 + sin 4t) + 1] u (relative degree 1, unbounded
///            coefficients), controlled by the same first-order law with y' = x2 + (2 + sin 4t) u seen as (5.1).
/// Throws std::invalid_argument for another `which` or bad options.
MracRun run_experiment_5_1(int which, const Experiment51Options& options = {});

/// Section 5.4: plant (s^2 - 6s + 2 sin 4t) y = [s(2 + sin 4t) + 1] u, model (s + 10) y_m = 100 sin t,
/// law (5.39)/(5.49)/(5.51) with the thesis's gains. Claim with theta_g: |e| <= 0.25 (about 2.5 %);
/// without theta_g the error is "unacceptable" (judged against the same bound).
struct Experiment54Options {
  SimulationOptions simulation{20.0, 1e-4, 10, 1e6};
  RelativeDegreeOneMracParams law;  // with_theta_g is overridden by the argument of run_experiment_5_4
  double transient_end = 2.0;       // as for Section 5.1: 2 leakage time constants 1/sigma
  double claimed_bound = 0.25;
};
MracRun run_experiment_5_4(bool with_theta_g, const Experiment54Options& options = {});

}  // namespace ntvarm::mrac
