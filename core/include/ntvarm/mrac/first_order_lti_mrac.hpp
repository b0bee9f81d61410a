// MRAC of a first-order LTI plant x' = a_p x + b_p u, b_p > 0 (Section 2.1):
//   u = theta_b r - theta_a x                        (2.4)
//   theta_a' = gamma e x,  theta_b' = -gamma e r       (2.5), gamma = 1 in the thesis
// for the model x_m' = -a_m x_m + b_m r (2.2). With phi_a = theta_a* - theta_a, phi_b = theta_b - theta_b*,
// L = (e^2 + (b_p / gamma)(phi_a^2 + phi_b^2)) / 2 has L' = -a_m e^2 <= 0 (Theorem 2.1).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace ntvarm::mrac {

struct FirstOrderLtiMracParams {
  double adaptation_gain = 1.0;  // gamma
  double theta_a_initial = 0.0;
  double theta_b_initial = 0.0;
};

/// The matching parameters for x' = a_p x + b_p u. The thesis writes theta_a* = (a_m - a_p)/b_p, which is
/// the value for a plant written x' = -a_p x + b_p u; for (2.1) as printed, theta_a* = (a_m + a_p)/b_p.
struct FirstOrderLtiIdealParameters {
  double theta_a = 0.0;
  double theta_b = 0.0;
};
FirstOrderLtiIdealParameters first_order_lti_ideal_parameters(double a_p, double b_p, double a_m, double b_m);

/// The Lyapunov function of Theorem 2.1 for the given state.
double first_order_lti_lyapunov(double e, double theta_a, double theta_b,
                                const FirstOrderLtiIdealParameters& ideal, double b_p,
                                double adaptation_gain);

/// Controller state: [theta_a, theta_b].
class FirstOrderLtiMrac {
 public:
  /// Throws std::invalid_argument for a non-positive or non-finite gain or non-finite initial values.
  explicit FirstOrderLtiMrac(const FirstOrderLtiMracParams& params);

  Eigen::VectorXd initial_state() const;
  double control(double t, double y, double r, const Eigen::VectorXd& state) const;
  Eigen::VectorXd state_rate(double t, double y, double e, double u, double r,
                             const Eigen::VectorXd& state) const;
  std::vector<std::string> parameter_names() const { return {"theta_a", "theta_b"}; }
  Eigen::VectorXd parameters(double y, const Eigen::VectorXd& state) const;

 private:
  FirstOrderLtiMracParams params_;
};

}  // namespace ntvarm::mrac
