#include "ntvarm/control/variable_structure.hpp"

#include <Eigen/SVD>
#include <stdexcept>

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/control/lyapunov.hpp"
#include "ntvarm/control/model_mismatch.hpp"
#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

VariableStructure::VariableStructure(const Model& controller_model, const VariableStructureParams& params)
    : model_(controller_model),
      data_(model_),
      kv_(diagonal_gain(params.kv, static_cast<Eigen::Index>(model_.dof()), "variable_structure", "kv")),
      kp_(diagonal_gain(params.kp, static_cast<Eigen::Index>(model_.dof()), "variable_structure", "kp")),
      alpha_(params.alpha),
      c1_(params.c1),
      phi_(params.phi),
      boundary_layer_(params.boundary_layer) {
  const std::string name = "variable_structure";
  check_scalar(alpha_, name, "alpha", false);
  if (alpha_ >= 1.0) throw std::invalid_argument(name + ": alpha must be < 1 (4.8)");
  check_scalar(c1_, name, "c1", false);
  for (int i = 0; i < 3; ++i) check_scalar(phi_(i), name, "phi[" + std::to_string(i) + "]", false);
  check_scalar(boundary_layer_, name, "boundary_layer", false);
  const auto n = static_cast<Eigen::Index>(model_.dof());
  Eigen::MatrixXd k(n, 2 * n);
  k << kv_.asDiagonal().toDenseMatrix(), kp_.asDiagonal().toDenseMatrix();
  gain_norm_ = Eigen::JacobiSVD<Eigen::MatrixXd>(k).singularValues()(0);
  q_ = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  q_.bottomRightCorner(n, n) = kp_.asDiagonal();
  p_ = solve_lyapunov(second_order_error_matrix(kv_, kp_), q_);
}

void VariableStructure::reset(const ControlInput& measured, bool /*clear_adaptation*/) {
  check_measured_state(measured, model_.dof(), type());
}

Eigen::VectorXd VariableStructure::update(const ControlInput& in) {
  check_control_input(in, model_.dof(), type());
  const auto n = static_cast<Eigen::Index>(model_.dof());
  const Eigen::VectorXd e = in.q_desired - in.q;
  const Eigen::VectorXd ed = in.qd_desired - in.qd;
  Eigen::VectorXd eps(2 * n);
  eps << ed, e;
  const double eps_norm = eps.norm();
  const double phi = phi_(0) + phi_(1) * eps_norm + phi_(2) * eps_norm * eps_norm;
  const double rho = (alpha_ * c1_ + alpha_ * gain_norm_ * eps_norm + phi) / (1.0 - alpha_);
  const Eigen::VectorXd w = p_.topRows(n) * eps;  // B^T P eps
  const double w_norm = w.norm();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  if (w_norm > boundary_layer_ && w_norm > 0.0) {
    u = rho / w_norm * w;
  } else if (boundary_layer_ > 0.0) {
    u = rho / boundary_layer_ * w;
  }
  last_rho_ = rho;
  last_w_norm_ = w_norm;
  last_eps_ = eps;
  const Eigen::VectorXd acceleration = in.qdd_desired + kv_.cwiseProduct(ed) + kp_.cwiseProduct(e) + u;
  return rnea(model_, data_, in.q, in.qd, acceleration);
}

// The law's parameters and the model it is given.
using VariableStructureConfig = WithModelMismatch<VariableStructureParams>;

NTVARM_REGISTER_CONTROLLER(variable_structure) {
  return make_registration<VariableStructureConfig>(
      "variable_structure", "computed torque with a variable-structure robustifying term (4.4-4.9)",
      {.uses_model = true}, [](const Model& m, const VariableStructureConfig& c) {
        return std::make_unique<VariableStructure>(c.model.apply(m), c.law);
      });
}

}  // namespace ntvarm
