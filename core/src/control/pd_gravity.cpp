#include "ntvarm/control/pd_gravity.hpp"

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/control/model_mismatch.hpp"
#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

PdGravity::PdGravity(const Model& model, const PdGravityParams& params)
    : model_(model),
      data_(model_),
      kv_(diagonal_gain(params.kv, static_cast<Eigen::Index>(model.dof()), "pd_gravity", "kv")),
      kp_(diagonal_gain(params.kp, static_cast<Eigen::Index>(model.dof()), "pd_gravity", "kp")),
      damp_velocity_error_(params.damp_velocity_error) {}

void PdGravity::reset(const ControlInput& measured, bool /*clear_adaptation*/) {
  check_measured_state(measured, model_.dof(), type());
}

Eigen::VectorXd PdGravity::update(const ControlInput& in) {
  check_control_input(in, model_.dof(), type());
  const Eigen::VectorXd damped = damp_velocity_error_ ? Eigen::VectorXd(in.qd - in.qd_desired) : in.qd;
  return -kv_.cwiseProduct(damped) - kp_.cwiseProduct(in.q - in.q_desired) +
         gravity_torque(model_, data_, in.q);
}

// The law's parameters and the model it is given.
using PdGravityConfig = WithModelMismatch<PdGravityParams>;

NTVARM_REGISTER_CONTROLLER(pd_gravity) {
  return make_registration<PdGravityConfig>("pd_gravity", "PD plus gravity compensation (4.1)",
                                            {.uses_model = true},
                                            [](const Model& m, const PdGravityConfig& c) {
                                              return std::make_unique<PdGravity>(c.model.apply(m), c.law);
                                            });
}

}  // namespace ntvarm
