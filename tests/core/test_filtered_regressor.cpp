// Identity (7.34): along a trajectory of the two-link arm integrated by RK4 under a known, sample-held
// torque, W zeta_true + F_* equals the low-pass filtered torque tau / (D + sigma), solved in the test.
#include <gtest/gtest.h>

#include <cmath>

#include "ntvarm/dynamics/filtered_regressor.hpp"
#include "ntvarm/dynamics/integrators.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using Eigen::VectorXd;

struct IdentityRun {
  double max_error = 0.0;     // max |W zeta + F_* - u| over the run, u computed here (below)
  double max_u_error = 0.0;   // max |u - the filter's own LP(tau)|
  double tolerance = 0.0;     // bound derived from the step size
  double max_filtered = 0.0;  // max |u|, for scale
};

IdentityRun run_identity(double dt, double sigma, double duration) {
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  FilteredRegressor filter(model, {sigma, dt, {1}});
  const VectorXd zeta = inertial_parameters(model).segment<10>(10);
  VectorXd q = VectorXd::Zero(2), qd = VectorXd::Zero(2), u = VectorXd::Zero(2), tau_prev = VectorXd::Zero(2);
  IdentityRun run;
  // Differences of b along the run bound the first-order-hold interpolation error (see below).
  VectorXd b_prev2, b_prev;
  double b_rate = 0.0, b_curv = 0.0;
  const VectorXd all = inertial_parameters(model);
  const int steps = static_cast<int>(std::round(duration / dt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    // A known torque: gravity compensation plus a multi-sine, so the arm moves through a large range.
    VectorXd tau = gravity_torque(model, data, q);
    tau(0) += 20.0 * std::sin(1.3 * t) + 5.0 * std::sin(4.1 * t);
    tau(1) += 4.0 * std::sin(2.1 * t + 0.3) - 6.0 * qd(1);
    // The target u = tau / (D + sigma) from rest, solved here rather than taken from the filter: over each
    // interval the torque is held, so u decays by e^(-sigma h) towards tau_prev / sigma.
    if (k > 0) u = std::exp(-sigma * dt) * u + (1.0 - std::exp(-sigma * dt)) / sigma * tau_prev;
    tau_prev = tau;
    filter.update(q, qd, tau);
    const VectorXd predicted = filter.regressor() * zeta + filter.known_part();
    run.max_error = std::max(run.max_error, (predicted - u).cwiseAbs().maxCoeff());
    run.max_u_error = std::max(run.max_u_error, (filter.filtered_torque() - u).cwiseAbs().maxCoeff());
    run.max_filtered = std::max(run.max_filtered, u.cwiseAbs().maxCoeff());
    momentum_regressors(model, data, q, qd);
    const VectorXd b = data.Y_remainder * all;
    if (k >= 1) b_rate = std::max(b_rate, (b - b_prev).cwiseAbs().maxCoeff() / dt);
    if (k >= 2) b_curv = std::max(b_curv, (b - 2 * b_prev + b_prev2).cwiseAbs().maxCoeff() / (dt * dt));
    b_prev2 = b_prev;
    b_prev = b;
    rk4_step(model, data, q, qd, tau, dt);
  }
  // Linear interpolation of a signal s between samples errs by at most h^2/8 max|s''| (s'' inside the
  // intervals); the filter 1/(D+sigma) has gain 1/sigma, so LP of that error is below h^2/8 max|s''| / sigma.
  // W zeta + F_* contains sigma LP(p) and LP(b). Inside a sample interval the torque is constant, so
  // p'' = d/dt (tau + b) = b': the bound is (h^2/8) (max|b'| + max|b''|/sigma). The torque filter is exact
  // for a held torque and RK4's error (O(h^4)) is far below this. A factor 2 covers derivatives measured by
  // differences of samples only.
  run.tolerance = 2.0 * dt * dt / 8.0 * (b_rate + b_curv / sigma);
  return run;
}

TEST(FilteredRegressor, IdentityHoldsAlongTrajectory) {
  for (double sigma : {2.0, 10.0, 20.0}) {
    const IdentityRun run = run_identity(1e-3, sigma, 5.0);
    SCOPED_TRACE("sigma = " + std::to_string(sigma));
    EXPECT_LT(run.max_error, run.tolerance);
    // The same recursion written twice: each of the 5000 steps adds ~eps of |u|, so at most ~1e-12 |u|.
    EXPECT_LT(run.max_u_error, 1e-12 * run.max_filtered);
    EXPECT_GT(run.max_filtered, 0.1);  // the identity is not trivially 0 = 0
    RecordProperty("max_error_sigma_" + std::to_string(static_cast<int>(sigma)),
                   std::to_string(run.max_error));
  }
}

TEST(FilteredRegressor, ErrorIsSecondOrderInStepSize) {
  const IdentityRun coarse = run_identity(4e-3, 10.0, 3.0);
  const IdentityRun fine = run_identity(1e-3, 10.0, 3.0);
  // Four times smaller step: sixteen times smaller error for a second-order scheme (allow 8x).
  EXPECT_LT(fine.max_error * 8.0, coarse.max_error);
}

TEST(FilteredRegressor, PlanarArmExcitesOnlyFourParameters) {
  // For the planar arm only [Izz, m, m cx, m cy] of link 2 enter the dynamics (the thesis's zeta, 7.5).
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  FilteredRegressor filter(model, {10.0, 1e-3, {}});
  EXPECT_EQ(filter.unknown_links(), std::vector<int>{1});
  VectorXd q = VectorXd::Zero(2), qd = VectorXd::Zero(2);
  Eigen::MatrixXd column_norms = Eigen::MatrixXd::Zero(1, 10);
  for (int k = 0; k < 2000; ++k) {
    VectorXd tau = gravity_torque(model, data, q);
    tau(0) += 10.0 * std::sin(0.002 * k * 3.0);
    tau(1) += 3.0 * std::cos(0.002 * k * 5.0);
    filter.update(q, qd, tau);
    column_norms += filter.regressor().colwise().norm();
    rk4_step(model, data, q, qd, tau, 1e-3);
  }
  // Columns: m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz.
  for (int c : {3, 4, 5, 6, 7, 8}) EXPECT_LT(column_norms(0, c), 1e-9) << "column " << c;
  for (int c : {0, 1, 2, 9}) EXPECT_GT(column_norms(0, c), 1e-3) << "column " << c;
}

TEST(FilteredRegressor, RejectsBadInput) {
  const Model model = builtin_robot("thesis2link");
  EXPECT_THROW(FilteredRegressor(model, {-1.0, 1e-3, {}}), std::invalid_argument);
  EXPECT_THROW(FilteredRegressor(model, {1.0, 0.0, {}}), std::invalid_argument);
  EXPECT_THROW(FilteredRegressor(model, {1.0, 1e-3, {5}}), std::invalid_argument);
  FilteredRegressor f(model, {1.0, 1e-3, {}});
  EXPECT_THROW(f.update(VectorXd::Zero(2), VectorXd::Zero(2), VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(f.update(VectorXd::Constant(2, NAN), VectorXd::Zero(2), VectorXd::Zero(2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm
