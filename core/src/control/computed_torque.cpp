#include "ntvarm/control/computed_torque.hpp"

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/control/model_mismatch.hpp"
#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

ComputedTorque::ComputedTorque(const Model& controller_model, const ComputedTorqueParams& params)
    : model_(controller_model),
      data_(model_),
      kv_(diagonal_gain(params.kv, static_cast<Eigen::Index>(model_.dof()), "computed_torque", "kv")),
      kp_(diagonal_gain(params.kp, static_cast<Eigen::Index>(model_.dof()), "computed_torque", "kp")) {}

void ComputedTorque::reset(const ControlInput& measured, bool /*clear_adaptation*/) {
  check_measured_state(measured, model_.dof(), type());
}

Eigen::VectorXd ComputedTorque::update(const ControlInput& in) {
  check_control_input(in, model_.dof(), type());
  const Eigen::VectorXd acceleration =
      in.qdd_desired + kv_.cwiseProduct(in.qd_desired - in.qd) + kp_.cwiseProduct(in.q_desired - in.q);
  return rnea(model_, data_, in.q, in.qd, acceleration);
}

// The law's parameters and the model it is given.
using ComputedTorqueConfig = WithModelMismatch<ComputedTorqueParams>;

NTVARM_REGISTER_CONTROLLER(computed_torque) {
  return make_registration<ComputedTorqueConfig>(
      "computed_torque", "computed torque with a fixed model (4.3)", {.uses_model = true},
      [](const Model& m, const ComputedTorqueConfig& c) {
        return std::make_unique<ComputedTorque>(c.model.apply(m), c.law);
      });
}

}  // namespace ntvarm
