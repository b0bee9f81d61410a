// The thesis's acceleration-free linear parameterization (7.32-7.56) as a causal discrete filter.
//
// With the generalized momentum p = M(q) qd = Y_p(q, qd) zeta and the remainder b = dK/dq - G = Y_b(q, qd)
// zeta, the dynamics read tau = d/dt p - b (7.32), so the low-pass filtered torque u = tau / (D + sigma)
// equals
//   F = D/(D + sigma) p - 1/(D + sigma) b = W zeta + F_*                                     (7.33-7.36)
// with the filtered regressor W = Y_p - sigma LP(Y_p) - LP(Y_b) restricted to the links whose parameters are
// unknown (7.56), and F_* the same expression for the known links at their known parameters.
// The filters start at rest: starting from qd(0) != 0 adds a transient that decays like exp(-sigma t).
//
// Discretization: the torque is held constant over a sample period (zero-order hold), so its filter uses the
// exact ZOH solution; p and b are continuous signals of the state, filtered with the exact solution for a
// piecewise-linear input (first-order hold), whose error is O(h^2) per unit time.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

struct FilteredRegressorOptions {
  double sigma = 10.0;             // filter pole [1/s]
  double dt = 1e-3;                // sample period [s]
  std::vector<int> unknown_links;  // links whose parameters are estimated; empty = the last link
};

class FilteredRegressor {
 public:
  FilteredRegressor(const Model& model, FilteredRegressorOptions options);

  /// Back to rest (all filter states zero).
  void reset();

  /// Takes the sample (q, qd) at the current step and the torque applied from this step until the next.
  /// After the call, regressor(), known_part() and filtered_torque() refer to this sample.
  void update(const VectorRef& q, const VectorRef& qd, const VectorRef& tau_applied);

  /// W (n x 10 m for m unknown links), columns in the order of inertial_parameters() per unknown link.
  const Eigen::MatrixXd& regressor() const { return w_; }
  /// F_* (7.36): the known links' share of the filtered dynamics.
  const Eigen::VectorXd& known_part() const { return known_; }
  /// u = tau / (D + sigma) (7.57) with tau held over each period.
  const Eigen::VectorXd& filtered_torque() const { return u_; }
  /// u - F_*: what W zeta must explain.
  Eigen::VectorXd target() const { return u_ - known_; }

  const std::vector<int>& unknown_links() const { return unknown_; }
  const Eigen::VectorXd& known_parameters() const { return known_parameters_; }
  std::size_t samples() const { return samples_; }

 private:
  Model model_;
  Data data_;
  FilteredRegressorOptions options_;
  std::vector<int> unknown_;
  Eigen::VectorXd known_parameters_;  // all 10 n parameters, unknown links' entries zero

  double decay_ = 0.0, hold_gain_ = 0.0, ramp_previous_ = 0.0, ramp_now_ = 0.0;

  // The unknown links' columns of the momentum and remainder regressors (n x 10 m) at this sample and the
  // previous one, and their filter states LP(Y_p), LP(Y_b). The known links enter only through
  // p_* = Y_p zeta_* and b_* = Y_b zeta_* (n): the filters are linear, so F_* = p_* - sigma LP(p_*) - LP(b_*)
  // is (7.56) times zeta_* without filtering their columns.
  Eigen::MatrixXd yp_now_, yb_now_, yp_prev_, yb_prev_, lp_yp_, lp_yb_;
  Eigen::VectorXd p_now_, b_now_, p_prev_, b_prev_, lp_p_, lp_b_;
  Eigen::VectorXd tau_prev_, u_, known_;
  Eigen::MatrixXd w_;
  std::size_t samples_ = 0;
};

}  // namespace ntvarm
