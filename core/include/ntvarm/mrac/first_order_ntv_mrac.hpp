// MRAC of a first-order NTV plant y' = -a_p(y,t) y + g_p(y,t) + b_p(y,t) u, b_p > 0 (Section 5.1):
//   u = theta_b u + theta_a y + theta_g + r = omega^T theta + r,  omega = [u, y, 1]          (5.4)
//     implemented as u = (theta_a y + theta_g + r) / (1 - theta_b)
//   theta = theta_n p(y),  p(y) = sqrt(y^2 + 1)
//   theta_n' + sigma theta_n = -(e / alpha) omega p(y)                                       (5.8)
// The matching value theta_b* = 1 - b_p (5.5) is below 1 - b_min for a known lower bound b_p >= b_min.
//
// Deviation from the thesis (on by default): projection of theta_b onto theta_b <= 1 - b_min. The literal law
// adapts theta_b freely; in experiment 1 of Section 5.1 it drives 1 - theta_b through zero (the division in
// (5.4) blows up) within the first second. With the projection the normalized rate of theta_b is set to 0
// while theta_b is at or above the bound and the rate points outwards, and the applied theta_b is clamped to
// the bound (the bound on theta_n moves with p(y)); the set contains theta_b*, so the projection does not
// increase the Lyapunov-like function v of (5.11) (the standard property of projection onto a convex set).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace ntvarm::mrac {

struct ThetaBProjection {
  bool enabled = true;
  double b_min = 1.0 / 3.0;  // known lower bound of b_p; theta_b <= 1 - b_min
};

struct FirstOrderNtvMracParams {
  double sigma = 1.0;
  double alpha = 0.001;
  Eigen::Vector3d theta_initial = Eigen::Vector3d::Zero();  // applied [theta_b, theta_a, theta_g] at y(0)
  ThetaBProjection projection;
};

/// The normalizing function p(y) = sqrt(y^2 + 1) of Assumption 5.1.
double normalizing_function(double y);

/// Controller state: normalized parameters theta_n = [theta_b, theta_a, theta_g] / p(y).
class FirstOrderNtvMrac {
 public:
  /// `initial_output` is y(0), used to normalize theta_initial. Throws std::invalid_argument for
  /// sigma < 0, alpha <= 0, b_min outside (0, 1], non-finite values, or theta_initial violating the
  /// projection.
  explicit FirstOrderNtvMrac(const FirstOrderNtvMracParams& params, double initial_output = 0.0);

  Eigen::VectorXd initial_state() const;
  double control(double t, double y, double r, const Eigen::VectorXd& state) const;
  Eigen::VectorXd state_rate(double t, double y, double e, double u, double r,
                             const Eigen::VectorXd& state) const;
  std::vector<std::string> parameter_names() const { return {"theta_b", "theta_a", "theta_g"}; }
  /// The applied (clamped, denormalized) parameters [theta_b, theta_a, theta_g].
  Eigen::VectorXd parameters(double y, const Eigen::VectorXd& state) const;

 private:
  double theta_b_max() const { return 1.0 - params_.projection.b_min; }

  FirstOrderNtvMracParams params_;
  double initial_output_;
};

}  // namespace ntvarm::mrac
