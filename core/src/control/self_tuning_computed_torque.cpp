#include "ntvarm/control/self_tuning_computed_torque.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

SelfTuningComputedTorque::SelfTuningComputedTorque(const Model& model,
                                                   const SelfTuningComputedTorqueParams& params)
    : model_(model), data_(model_), regularize_(params.regularize_inertia), floor_(params.inertia_floor) {
  const std::string name = "self_tuning_computed_torque";
  const auto n = static_cast<Eigen::Index>(model_.dof());
  kv_ = diagonal_gain(params.kv, n, name, "kv");
  kp_ = diagonal_gain(params.kp, n, name, "kp");
  check_scalar(floor_, name, "inertia_floor", false);
  unknown_links_ =
      params.unknown_links.empty() ? std::vector<std::size_t>{model_.dof() - 1} : params.unknown_links;
  for (std::size_t i = 0; i < unknown_links_.size(); ++i) {
    if (unknown_links_[i] >= model_.dof()) {
      throw std::invalid_argument(name + ": unknown link index " + std::to_string(unknown_links_[i]) +
                                  " out of range (model has " + std::to_string(model_.dof()) + " links)");
    }
    if (std::count(unknown_links_.begin(), unknown_links_.end(), unknown_links_[i]) > 1) {
      throw std::invalid_argument(name + ": unknown link " + std::to_string(unknown_links_[i]) +
                                  " listed twice");
    }
  }
  const auto unknown_size = static_cast<Eigen::Index>(kParametersPerLink * unknown_links_.size());
  Eigen::VectorXd unknown = Eigen::VectorXd::Zero(unknown_size);
  if (params.initial_unknown_parameters.size() != 0) {
    if (params.initial_unknown_parameters.size() != unknown_size) {
      throw std::invalid_argument(name + ": initial_unknown_parameters has " +
                                  std::to_string(params.initial_unknown_parameters.size()) +
                                  " entries, expected " + std::to_string(unknown_size));
    }
    if (!params.initial_unknown_parameters.allFinite()) {
      throw std::invalid_argument(name + ": initial_unknown_parameters is not finite");
    }
    unknown = params.initial_unknown_parameters;
  }
  initial_ = inertial_parameters(model_);
  for (std::size_t i = 0; i < unknown_links_.size(); ++i) {
    initial_.segment<kParametersPerLink>(kParametersPerLink * static_cast<Eigen::Index>(unknown_links_[i])) =
        unknown.segment<kParametersPerLink>(kParametersPerLink * static_cast<Eigen::Index>(i));
  }
  parameters_ = initial_;
}

void SelfTuningComputedTorque::reset(const ControlInput& measured, bool clear_adaptation) {
  check_measured_state(measured, model_.dof(), type());
  if (clear_adaptation) parameters_ = initial_;
}

bool SelfTuningComputedTorque::set_parameters(const Eigen::VectorXd& p) {
  const Eigen::Index full = parameters_.size();
  const auto partial = static_cast<Eigen::Index>(kParametersPerLink * unknown_links_.size());
  if (p.size() != full && p.size() != partial) {
    ++rejected_;
    last_rejection_ = "parameter vector has " + std::to_string(p.size()) + " entries, expected " +
                      std::to_string(full) + " (all links) or " + std::to_string(partial) +
                      " (unknown links)";
    return false;
  }
  if (!p.allFinite()) {
    ++rejected_;
    last_rejection_ = "parameter vector has a non-finite entry";
    return false;
  }
  if (p.size() == full) {
    parameters_ = p;
  } else {
    for (std::size_t i = 0; i < unknown_links_.size(); ++i) {
      parameters_.segment<kParametersPerLink>(kParametersPerLink *
                                              static_cast<Eigen::Index>(unknown_links_[i])) =
          p.segment<kParametersPerLink>(kParametersPerLink * static_cast<Eigen::Index>(i));
    }
  }
  return true;
}

bool SelfTuningComputedTorque::accepts_estimate_size(Eigen::Index size) const {
  return size == parameters_.size() ||
         size == static_cast<Eigen::Index>(kParametersPerLink * unknown_links_.size());
}

bool SelfTuningComputedTorque::set_parameter_estimate(const Eigen::VectorXd& parameters, std::string& why) {
  if (set_parameters(parameters)) return true;
  why = last_rejection_;
  return false;
}

Eigen::VectorXd SelfTuningComputedTorque::update(const ControlInput& in) {
  check_control_input(in, model_.dof(), type());
  const auto n = static_cast<Eigen::Index>(model_.dof());
  const Eigen::VectorXd psi =
      in.qdd_desired - kv_.cwiseProduct(in.qd - in.qd_desired) - kp_.cwiseProduct(in.q - in.q_desired);
  last_regularized_ = false;
  if (!regularize_) return regressor(model_, data_, in.q, in.qd, psi) * parameters_;

  // V^ q' + G^ and the columns of M^, all linear in the parameters: M^ e_j = Y(q, 0, e_j) p - G^.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd bias = regressor(model_, data_, in.q, in.qd, zero) * parameters_;
  const Eigen::VectorXd gravity = regressor(model_, data_, in.q, zero, zero) * parameters_;
  Eigen::MatrixXd inertia(n, n);
  Eigen::VectorXd unit = zero;
  for (Eigen::Index j = 0; j < n; ++j) {
    unit(j) = 1.0;
    inertia.col(j) = regressor(model_, data_, in.q, zero, unit) * parameters_ - gravity;
    unit(j) = 0.0;
  }
  inertia = 0.5 * (inertia + inertia.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(inertia);
  // A relative tolerance keeps round-off (an exactly singular M^ giving -1e-17) from counting as regularized.
  const double tolerance = 1e-12 * std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
  if (eig.eigenvalues().minCoeff() < floor_ - tolerance) {
    last_regularized_ = true;
    inertia =
        eig.eigenvectors() * eig.eigenvalues().cwiseMax(floor_).asDiagonal() * eig.eigenvectors().transpose();
  }
  return inertia * psi + bias;
}

void SelfTuningComputedTorque::restore_adaptive_state(const Eigen::VectorXd& state) {
  if (state.size() != parameters_.size()) {
    throw std::invalid_argument(type() + ": adaptive state has " + std::to_string(state.size()) +
                                " entries, expected " + std::to_string(parameters_.size()));
  }
  if (!state.allFinite()) throw std::invalid_argument(type() + ": adaptive state is not finite");
  parameters_ = state;
}

NTVARM_REGISTER_CONTROLLER(self_tuning_computed_torque) {
  return make_registration<SelfTuningComputedTorqueParams>(
      "self_tuning_computed_torque", "computed torque at the estimator's parameter estimates (7.2)",
      {.adaptive_state = true, .takes_parameter_estimates = true, .uses_model = true},
      [](const Model& m, const SelfTuningComputedTorqueParams& p) {
        return std::make_unique<SelfTuningComputedTorque>(m, p);  // checks the initial vector's size
      });
}

}  // namespace ntvarm
