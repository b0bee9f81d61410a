#include "ntvarm/mrac/rk4.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ntvarm::mrac {
namespace {

// Integrates the rotation x' = [x1, -x0] over [0, 2] and returns the final error against the exact solution.
double rotation_error(double h) {
  auto f = [](double, const Eigen::VectorXd& x) { return Eigen::VectorXd(Eigen::Vector2d(x(1), -x(0))); };
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const long steps = std::lround(2.0 / h);
  for (long k = 0; k < steps; ++k) x = rk4_step(f, static_cast<double>(k) * h, x, h);
  return (x - Eigen::Vector2d(std::cos(2.0), -std::sin(2.0))).norm();
}

TEST(Rk4, FourthOrderConvergence) {
  // Global error of RK4 is C h^4 + O(h^5): halving h divides it by 16; with h = 0.05 the O(h^5) term is a
  // relative correction of order h, so the ratio lies within 16 (1 +- 0.1).
  const double ratio = rotation_error(0.05) / rotation_error(0.025);
  EXPECT_NEAR(ratio, 16.0, 1.6);
}

TEST(Rk4, TimeDependentRightHandSide) {
  // x' = cos t: RK4 reduces to Simpson's rule per step, error per unit time <= h^4 max|x^(5)| / 2880.
  auto f = [](double t, const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(1, std::cos(t)); };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const double h = 0.1;
  for (int k = 0; k < 30; ++k) x = rk4_step(f, k * h, x, h);
  EXPECT_NEAR(x(0), std::sin(3.0), 3.0 * std::pow(h, 4) / 2880.0);
}

}  // namespace
}  // namespace ntvarm::mrac
