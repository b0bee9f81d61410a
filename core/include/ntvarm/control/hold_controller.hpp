// The fallback controller: holds the joint positions measured when it was activated (reset) with PD control
// and gravity compensation (4.1 with a constant set point), ignoring the desired trajectory.
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct HoldParams {
  Eigen::VectorXd kv = Eigen::VectorXd::Constant(1, 40.0);   // one value or one per joint [N m s/rad]
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 400.0);  // [N m/rad]

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(
        NTVARM_FIELD(kv).doc("velocity gain").unit("N m s/rad").shape(Shape::one_or_per_joint).positive());
    a->Visit(NTVARM_FIELD(kp).doc("position gain").unit("N m/rad").shape(Shape::one_or_per_joint).positive());
  }
};

class HoldController final : public Controller {
 public:
  HoldController(const Model& model, const HoldParams& params = {});

  std::string type() const override { return "hold"; }
  /// Latches measured.q as the position to hold.
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  /// Only q and qd of the input are used (the desired fields may be empty). Before the first reset it holds
  /// the position of its first update.
  Eigen::VectorXd update(const ControlInput& input) override;

  const Eigen::VectorXd& hold_position() const { return hold_; }

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd kv_, kp_;
  Eigen::VectorXd hold_;
};

}  // namespace ntvarm
