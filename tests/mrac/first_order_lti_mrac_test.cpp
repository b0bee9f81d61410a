#include "ntvarm/mrac/first_order_lti_mrac.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ntvarm/mrac/siso_closed_loop.hpp"
#include "ntvarm/mrac/siso_plants.hpp"

namespace ntvarm::mrac {
namespace {

// Unstable plant x' = x + 2u following x_m' = -3 x_m + 3 r, r rich enough (two sines) for parameter
// convergence.
constexpr double kAp = 1.0, kBp = 2.0, kAm = 3.0, kBm = 3.0;

MracRun run_lti(double step) {
  FirstOrderReferenceModel model;
  model.a_m = kAm;
  model.b_m = kBm;
  model.reference = [](double t) { return 4.0 * std::sin(t) + 2.0 * std::sin(2.7 * t); };
  const FirstOrderLtiMrac controller(FirstOrderLtiMracParams{});
  SimulationOptions options{60.0, step, 1, 1e6};
  return simulate_siso(first_order_lti_plant(kAp, kBp, 0.5), model, controller, options, "first_order_lti");
}

TEST(FirstOrderLtiMrac, ErrorConvergesAndLyapunovFunctionIsNonincreasing) {
  const double h = 1e-3;
  const MracRun run = run_lti(h);
  ASSERT_FALSE(run.summary.diverged);
  const auto& t = run.column("time");
  const auto& e = run.column("error");
  const auto& theta_a = run.column("theta_a");
  const auto& theta_b = run.column("theta_b");
  const FirstOrderLtiIdealParameters ideal = first_order_lti_ideal_parameters(kAp, kBp, kAm, kBm);

  std::vector<double> L(t.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    L[k] = first_order_lti_lyapunov(e[k], theta_a[k], theta_b[k], ideal, kBp, 1.0);

  // L' = -a_m e^2 <= 0 (Theorem 2.1). The integrated L can only rise by RK4 error: the local error per step
  // is O(h^5) times derivatives of size O(10), far below 1e-12 L(0) per step at h = 1e-3.
  double worst_rise = 0.0;
  for (std::size_t k = 1; k < L.size(); ++k) worst_rise = std::max(worst_rise, L[k] - L[k - 1]);
  EXPECT_LE(worst_rise, 1e-12 * L.front());

  // Energy balance L(0) - L(T) = a_m int e^2 dt (trapezoid rule: relative error ~ h^2 |(e^2)''| / 12 < 1e-5).
  double integral = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) integral += 0.5 * h * (e[k] * e[k] + e[k - 1] * e[k - 1]);
  EXPECT_NEAR(L.front() - L.back(), kAm * integral, 1e-5 * (L.front() - L.back()));

  // e -> 0: with the two-sine reference the regressor is persistently exciting, so the convergence is
  // exponential; over the last 10 s |e| is below 1 % of its peak and the parameters are near the ideal ones.
  double early = 0.0, late = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 10.0) early = std::max(early, std::abs(e[k]));
    if (t[k] >= 50.0) late = std::max(late, std::abs(e[k]));
  }
  std::printf("first-order LTI: max|e| first 10 s = %.4g, last 10 s = %.4g, L(0) = %.4g, L(T) = %.4g\n",
              early, late, L.front(), L.back());
  EXPECT_LT(late, 0.01 * early);
  EXPECT_NEAR(theta_a.back(), ideal.theta_a, 0.05 * std::abs(ideal.theta_a));
  EXPECT_NEAR(theta_b.back(), ideal.theta_b, 0.05 * std::abs(ideal.theta_b));
}

TEST(FirstOrderLtiMrac, RejectsBadInput) {
  FirstOrderLtiMracParams bad;
  bad.adaptation_gain = 0.0;
  EXPECT_THROW(FirstOrderLtiMrac{bad}, std::invalid_argument);
  EXPECT_THROW(first_order_lti_ideal_parameters(1.0, -1.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(first_order_lti_plant(std::nan(""), 1.0), std::invalid_argument);
  EXPECT_THROW(run_lti(-1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::mrac
