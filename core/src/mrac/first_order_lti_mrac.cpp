#include "ntvarm/mrac/first_order_lti_mrac.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::mrac {

FirstOrderLtiIdealParameters first_order_lti_ideal_parameters(double a_p, double b_p, double a_m,
                                                              double b_m) {
  if (!(b_p > 0.0) || !std::isfinite(b_p)) {
    throw std::invalid_argument("first_order_lti_ideal_parameters: b_p must be finite and > 0");
  }
  return {(a_m + a_p) / b_p, b_m / b_p};
}

double first_order_lti_lyapunov(double e, double theta_a, double theta_b,
                                const FirstOrderLtiIdealParameters& ideal, double b_p,
                                double adaptation_gain) {
  const double phi_a = ideal.theta_a - theta_a;
  const double phi_b = theta_b - ideal.theta_b;
  return 0.5 * (e * e + (b_p / adaptation_gain) * (phi_a * phi_a + phi_b * phi_b));
}

FirstOrderLtiMrac::FirstOrderLtiMrac(const FirstOrderLtiMracParams& params) : params_(params) {
  if (!(std::isfinite(params.adaptation_gain) && params.adaptation_gain > 0.0)) {
    throw std::invalid_argument("FirstOrderLtiMracParams.adaptation_gain must be finite and > 0");
  }
  if (!std::isfinite(params.theta_a_initial) || !std::isfinite(params.theta_b_initial)) {
    throw std::invalid_argument("FirstOrderLtiMracParams: initial parameters must be finite");
  }
}

Eigen::VectorXd FirstOrderLtiMrac::initial_state() const {
  return Eigen::Vector2d(params_.theta_a_initial, params_.theta_b_initial);
}

double FirstOrderLtiMrac::control(double, double y, double r, const Eigen::VectorXd& state) const {
  return state(1) * r - state(0) * y;  // (2.4)
}

Eigen::VectorXd FirstOrderLtiMrac::state_rate(double, double y, double e, double, double r,
                                              const Eigen::VectorXd&) const {
  return Eigen::Vector2d(params_.adaptation_gain * e * y, -params_.adaptation_gain * e * r);  // (2.5)
}

Eigen::VectorXd FirstOrderLtiMrac::parameters(double, const Eigen::VectorXd& state) const { return state; }

}  // namespace ntvarm::mrac
