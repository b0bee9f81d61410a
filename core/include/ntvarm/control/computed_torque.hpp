// Computed-torque control (4.3): tau = M^(q) (q_d'' + Kv e' + Kp e) + V^(q', q) q' + G^(q), e = q_d - q,
// evaluated in one inverse-dynamics pass (RNEA) of the controller's model. With the exact model the error
// obeys e'' + Kv e' + Kp e = 0; with a wrong model it is driven by the mismatch of Section 4.3.
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct ComputedTorqueParams {
  // The thesis gives no gains for (4.3); these are the gains of its Section 7.5 (the same law, (7.2)):
  // omega_n = 20 rad/s, critically damped.
  Eigen::VectorXd kv = Eigen::VectorXd::Constant(1, 40.0);   // one value or one per joint [1/s]
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 400.0);  // [1/s^2]

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(kv)
                 .doc("velocity gain K_v (4.3)")
                 .unit("1/s")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(kp)
                 .doc("position gain K_p (4.3)")
                 .unit("1/s^2")
                 .shape(Shape::one_or_per_joint)
                 .positive());
  }
};

class ComputedTorque final : public Controller {
 public:
  /// `controller_model` is the model the law believes in: the plant's own for exact compensation, or a wrong
  /// one (see scale_inertial_parameters) to study the mismatch.
  ComputedTorque(const Model& controller_model, const ComputedTorqueParams& params = {});

  std::string type() const override { return "computed_torque"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  Eigen::VectorXd update(const ControlInput& input) override;

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd kv_, kp_;
};

}  // namespace ntvarm
