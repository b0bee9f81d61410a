// PD control with gravity compensation (4.1): tau = -Kv q' - Kp e + G(q), e = q - q_d.
// Asymptotically stable for a set point with exact G (Theorem 4.1, Arimoto); for tracking the error stays
// bounded but does not vanish.
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct PdGravityParams {
  // The thesis gives no gains for (4.1); these are the gains of its Section 7.5 (critically damped at 20
  // rad/s for a unit inertia).
  Eigen::VectorXd kv = Eigen::VectorXd::Constant(1, 40.0);   // one value or one per joint [N m s/rad]
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 400.0);  // [N m/rad]
  // false: damp the measured velocity, as (4.1) does; true: damp the velocity error q' - q_d' (better
  // tracking).
  bool damp_velocity_error = false;

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(kv)
                 .doc("velocity gain K_v (4.1)")
                 .unit("N m s/rad")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(kp)
                 .doc("position gain K_p (4.1)")
                 .unit("N m/rad")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(damp_velocity_error)
                 .doc("damp the velocity error q' - q_d' instead of the measured velocity"));
  }
};

class PdGravity final : public Controller {
 public:
  /// `model` gives G(q) (pass a perturbed model to study inexact compensation).
  PdGravity(const Model& model, const PdGravityParams& params = {});

  std::string type() const override { return "pd_gravity"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  Eigen::VectorXd update(const ControlInput& input) override;

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd kv_, kp_;
  bool damp_velocity_error_;
};

}  // namespace ntvarm
