#include "ntvarm/control/robot_mrac.hpp"

#include <cmath>
#include <stdexcept>

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/control/lyapunov.hpp"

namespace ntvarm {

RobotMrac::RobotMrac(std::size_t dof, const RobotMracParams& params)
    : dof_(dof),
      alpha_(params.alpha),
      sigma_scale_(params.sigma_scale),
      sigma_offset_(params.sigma_offset),
      sigma_constant_(params.sigma_constant),
      integration_(params.integration) {
  const std::string name = "robot_mrac";
  if (dof == 0) throw std::invalid_argument(name + ": needs at least one joint");
  const auto n = static_cast<Eigen::Index>(dof);
  kv_ = diagonal_gain(params.kv, n, name, "kv");
  kp_ = diagonal_gain(params.kp, n, name, "kp");
  check_scalar(alpha_, name, "alpha", true);
  check_scalar(sigma_scale_, name, "sigma_scale", false);
  check_scalar(sigma_offset_, name, "sigma_offset", false);
  check_scalar(sigma_constant_, name, "sigma_constant", false);
  check_scalar(params.q_weight, name, "q_weight", true);
  // -A_m is the Hurwitz matrix of the model y_m' = -A_m y_m; P A_m + A_m^T P = Q is (-A_m)^T P + P (-A_m) =
  // -Q.
  p_ = solve_lyapunov(second_order_error_matrix(kv_, kp_),
                      params.q_weight * Eigen::MatrixXd::Identity(2 * n, 2 * n));
  p_star_t_ = p_.leftCols(n).transpose();
  theta_ = Eigen::MatrixXd::Zero(n, 3 * n + 1);
  to_string(integration_);  // rejects an out-of-range enum value
}

void RobotMrac::reset(const ControlInput& measured, bool clear_adaptation) {
  check_measured_state(measured, dof_, type());
  if (clear_adaptation) theta_.setZero();
  has_previous_ = false;
}

Eigen::VectorXd RobotMrac::update(const ControlInput& in) {
  check_control_input(in, dof_, type());
  const auto n = static_cast<Eigen::Index>(dof_);
  const double speed_squared = in.qd.squaredNorm();
  const Eigen::VectorXd r = in.qdd_desired + kv_.cwiseProduct(in.qd_desired) + kp_.cwiseProduct(in.q_desired);
  Eigen::VectorXd omega(3 * n + 1);
  omega << 1.0, in.qd * std::sqrt(speed_squared + 1.0), in.q, r;
  Eigen::VectorXd e(2 * n);
  e << in.qd - in.qd_desired, in.q - in.q_desired;
  const double sigma = sigma_constant_ + sigma_scale_ * std::sqrt(sigma_offset_ + speed_squared);
  Eigen::MatrixXd forcing = -(1.0 / alpha_) * (p_star_t_ * e) * omega.transpose();  // (5.30)
  if (in.dt > 0.0) {
    if (!uses_previous_sample(integration_)) {
      step_leaky_law(integration_, in.dt, sigma, forcing, theta_);
    } else if (has_previous_) {
      step_leaky_law(integration_, in.dt, previous_sigma_, previous_forcing_, theta_);
    }
  }
  previous_forcing_ = std::move(forcing);
  previous_sigma_ = sigma;
  has_previous_ = true;
  return theta_ * omega;
}

Eigen::VectorXd RobotMrac::adaptive_state() const {
  return Eigen::Map<const Eigen::VectorXd>(theta_.data(), theta_.size());
}

void RobotMrac::restore_adaptive_state(const Eigen::VectorXd& state) {
  if (state.size() != theta_.size()) {
    throw std::invalid_argument(type() + ": adaptive state has " + std::to_string(state.size()) +
                                " entries, expected " + std::to_string(theta_.size()));
  }
  if (!state.allFinite()) throw std::invalid_argument(type() + ": adaptive state is not finite");
  theta_ = Eigen::Map<const Eigen::MatrixXd>(state.data(), theta_.rows(), theta_.cols());
}

NTVARM_REGISTER_CONTROLLER(robot_mrac) {
  return make_registration<RobotMracParams>(
      "robot_mrac", "model-reference adaptive control of the arm, sigma-modified (5.27)",
      {.adaptive_state = true, .uses_model = false},
      [](const Model& m, const RobotMracParams& p) { return std::make_unique<RobotMrac>(m.dof(), p); });
}

}  // namespace ntvarm
