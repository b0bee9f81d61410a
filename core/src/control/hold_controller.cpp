#include "ntvarm/control/hold_controller.hpp"

#include <cmath>
#include <stdexcept>

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

HoldController::HoldController(const Model& model, const HoldParams& params)
    : model_(model),
      data_(model_),
      kv_(diagonal_gain(params.kv, static_cast<Eigen::Index>(model.dof()), "hold", "kv")),
      kp_(diagonal_gain(params.kp, static_cast<Eigen::Index>(model.dof()), "hold", "kp")) {}

void HoldController::reset(const ControlInput& measured, bool /*clear_adaptation*/) {
  check_measured_state(measured, model_.dof(), type());
  hold_ = measured.q;
}

Eigen::VectorXd HoldController::update(const ControlInput& in) {
  // The fallback must not depend on a (possibly broken) trajectory source: check only what it uses.
  check_measured_state(in, model_.dof(), type());
  if (hold_.size() == 0) hold_ = in.q;
  return -kv_.cwiseProduct(in.qd) - kp_.cwiseProduct(in.q - hold_) + gravity_torque(model_, data_, in.q);
}

NTVARM_REGISTER_CONTROLLER(hold) {
  return make_registration<HoldParams>(
      "hold", "holds the position it was reset at, PD plus gravity (the fallback)", {.uses_model = true},
      [](const Model& m, const HoldParams& p) { return std::make_unique<HoldController>(m, p); });
}

}  // namespace ntvarm
