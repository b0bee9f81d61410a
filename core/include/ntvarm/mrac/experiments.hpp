// The in-process simulation experiments of Chapter 5 (Sections 5.1 and 5.4) as functions returning time
// series (MracRun) and a summary judged against the thesis's claim.
#pragma once

#include <optional>

#include "ntvarm/mrac/mrac_run.hpp"
#include "ntvarm/mrac/relative_degree_one_mrac.hpp"
#include "ntvarm/mrac/siso_closed_loop.hpp"

namespace ntvarm::mrac {

/// Section 5.1: law (5.4)/(5.8), sigma = 1, alpha = 0.001, all initial parameters 0, model
/// y_m' + 10 y_m = 20(1 - cos pi t). Claim: |e| < 0.04 after the transient, "about 2 % of the model output";
/// as 0.04 is 2 % of the mean model output (2.0), experiment 2's "within 2 %" is read as 0.02 mean|y_m|.
struct Experiment51Options {
  // RK4 step 2.5e-4 s, samples every 1 ms. The adaptive loop (e, theta) is stiff: it oscillates at up to
  // sqrt(|omega|^2 p(y)^2 / alpha) ~ 1e3-5e3 rad/s, and RK4 is stable only for |h lambda| < 2.8 on the
  // imaginary axis; experiment 1 diverges numerically at 2e-3 s, so 2.5e-4 s keeps a factor 8 of margin.
  // Halving it changes max |e| by < 1e-5 (tests/mrac/mrac_experiments_test.cpp).
  SimulationOptions simulation{10.0, 2.5e-4, 4, 1e6};
  double sigma = 1.0;
  double alpha = 0.001;
  bool projection = true;       // deviation, see first_order_ntv_mrac.hpp
  std::optional<double> b_min;  // default: the plant's known bound (1/3 in experiment 1, 1 in experiment 2)
  // Judged window starts at 2 s: the sigma-leakage time constant is 1/sigma = 1 s, so by 2 s the start-up
  // adaptation (theta from 0) has settled to its periodic regime; the model's own time constant is 0.1 s.
  double transient_end = 2.0;
  std::optional<double> claimed_bound;  // default: 0.04 (experiment 1), 0.02 mean|y_m| (experiment 2)
};

/// which = 1: x'(2 + cos v) + 5x - (1 + cos v)(2 + cos v) = u, v' = x.
/// which = 2: (s^2 - 0.6|y| s + 0.2|y| sin 4t) y = [s(2 + sin 4t) + 1] u (relative degree 1, unbounded
///            coefficients), controlled by the same first-order law with y' = x2 + (2 + sin 4t) u seen as
///            (5.1).
/// Measured (defaults): experiment 1 max|e| = 0.0329 (claim holds); the literal law (projection = false)
/// drives 1 - theta_b through 0 at t = 0.034 s and fails (max|e| 4-72 or a numerical divergence, depending on
/// the step). Experiment 2 with the tight bound theta_b <= 0 gives 0.0410 against 0.02 mean|y_m| = 0.0400 (a
/// narrow miss); the literal law gives 0.0280 and b_min = 1/3 gives 0.0290.
/// Throws std::invalid_argument for another `which` or bad options.
MracRun run_experiment_5_1(int which, const Experiment51Options& options = {});

/// Section 5.4: plant (s^2 - 6s + 2 sin 4t) y = [s(2 + sin 4t) + 1] u, model (s + 10) y_m = 100 sin t,
/// law (5.39)/(5.49)/(5.51) with the thesis's gains. Claim with theta_g: |e| <= 0.25 (about 2.5 %);
/// without theta_g the error is "unacceptable" (judged against the same bound).
struct Experiment54Options {
  // RK4 step 1e-3 s: here the right-hand side is smooth and halving the step changes e by < 1e-6 with the
  // fourth-order ratio 16 (tests/mrac).
  SimulationOptions simulation{20.0, 1e-3, 1, 1e6};
  RelativeDegreeOneMracParams law;  // with_theta_g is overridden by the argument of run_experiment_5_4
  double transient_end = 2.0;       // as for Section 5.1: 2 leakage time constants 1/sigma
  double claimed_bound = 0.25;
};
/// Measured: max|e| after 2 s = 0.0863 with theta_g, 0.1039 without (ratio 1.20): the thesis's "unacceptable"
/// without theta_g is not reproduced (both plant-operator readings of s(2 + sin 4t) were tried). Before 2 s
/// the start-up transient reaches 2.9 (with) and 3.9 (without).
MracRun run_experiment_5_4(bool with_theta_g, const Experiment54Options& options = {});

}  // namespace ntvarm::mrac
