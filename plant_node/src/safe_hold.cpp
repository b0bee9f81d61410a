#include "ntvarm/plant/safe_hold.hpp"

#include <stdexcept>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm::plant {

HoldMode parse_hold_mode(const std::string& name) {
  if (name == "gravity" || name == "gravity_damping") return HoldMode::gravity_damping;
  if (name == "zero" || name == "zero_torque") return HoldMode::zero_torque;
  throw std::invalid_argument("unknown hold mode '" + name + "' (gravity, zero)");
}

SafeHold::SafeHold(const Model& nominal_model, HoldMode mode, double damping)
    : model_(nominal_model), data_(nominal_model), mode_(mode), damping_(damping) {
  if (!(damping >= 0.0)) throw std::invalid_argument("hold damping must be non-negative");
}

Eigen::VectorXd SafeHold::torque(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  if (mode_ == HoldMode::zero_torque) return Eigen::VectorXd::Zero(q.size());
  return gravity_torque(model_, data_, q) - damping_ * qd;
}

}  // namespace ntvarm::plant
