#include "ntvarm/mrac/first_order_ntv_mrac.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ntvarm::mrac {

double normalizing_function(double y) { return std::sqrt(y * y + 1.0); }

FirstOrderNtvMrac::FirstOrderNtvMrac(const FirstOrderNtvMracParams& params, double initial_output)
    : params_(params), initial_output_(initial_output) {
  if (!(std::isfinite(params.sigma) && params.sigma >= 0.0)) {
    throw std::invalid_argument("FirstOrderNtvMracParams.sigma must be finite and >= 0");
  }
  if (!(std::isfinite(params.alpha) && params.alpha > 0.0)) {
    throw std::invalid_argument("FirstOrderNtvMracParams.alpha must be finite and > 0");
  }
  if (!params.theta_initial.allFinite() || !std::isfinite(initial_output)) {
    throw std::invalid_argument("FirstOrderNtvMracParams.theta_initial and initial_output must be finite");
  }
  if (params.projection.enabled) {
    const double b_min = params.projection.b_min;
    if (!(b_min > 0.0 && b_min <= 1.0)) {
      throw std::invalid_argument("ThetaBProjection.b_min must be in (0, 1]");
    }
    if (params.theta_initial(0) > theta_b_max()) {
      throw std::invalid_argument(
          "FirstOrderNtvMracParams.theta_initial: theta_b above the projection bound 1 - b_min");
    }
  } else if (params.theta_initial(0) == 1.0) {
    throw std::invalid_argument("FirstOrderNtvMracParams.theta_initial: theta_b = 1 makes (5.4) singular");
  }
}

Eigen::VectorXd FirstOrderNtvMrac::initial_state() const {
  return params_.theta_initial / normalizing_function(initial_output_);
}

Eigen::VectorXd FirstOrderNtvMrac::parameters(double y, const Eigen::VectorXd& state) const {
  Eigen::VectorXd theta = state * normalizing_function(y);
  if (params_.projection.enabled) theta(0) = std::min(theta(0), theta_b_max());
  return theta;
}

double FirstOrderNtvMrac::control(double, double y, double r, const Eigen::VectorXd& state) const {
  const Eigen::VectorXd theta = parameters(y, state);
  return (theta(1) * y + theta(2) + r) / (1.0 - theta(0));  // (5.4)
}

Eigen::VectorXd FirstOrderNtvMrac::state_rate(double, double y, double e, double u, double,
                                              const Eigen::VectorXd& state) const {
  const double p = normalizing_function(y);
  const Eigen::Vector3d omega(u, y, 1.0);
  Eigen::VectorXd rate = -params_.sigma * state - (e / params_.alpha) * p * omega;  // (5.8)
  if (params_.projection.enabled && state(0) * p >= theta_b_max() && rate(0) > 0.0) rate(0) = 0.0;
  return rate;
}

}  // namespace ntvarm::mrac
