// Adaptive control of Slotine and Li (4.16)-(4.17):
//   e = q - q_d,  s = e' + Lambda e,  v_r = q_d' - Lambda e,  a_r = q_d'' - Lambda e',
//   tau = -K s + Y(q, q', v_r, a_r) p^,
//   p^' = -Gamma [Y^T s + sigma (p^ - p0) + nu |s| (p^ - p0)],
// Y from ReferenceRegressor (Y p = M a_r + V v_r + G, the skew-consistent V), p the 10n inertial parameters.
// With sigma = nu = 0 (the thesis's law, with Gamma = I there) L = 1/2 s^T M s + 1/2 p~^T Gamma^-1 p~ has
// L' = -s^T K s. sigma is the sigma-modification and nu the e1-modification (Narendra and Annaswamy), both
// pulling towards the prior p0 = the initial parameters, for robustness to disturbances.
// Discretization: p^ - p0 follows X' = -Gamma c X + F (c = sigma + nu |s|, F = -Gamma Y^T s), stepped over
// the input's dt by one of control/adaptive_law_integration.hpp (default current_sample_euler: explicit Euler
// with the current sample's Y and s), then the torque with the updated estimate (as RobotMrac). With
// sigma = nu = 0 (the thesis's law) current_sample_euler, implicit_euler and exact_hold coincide.
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/adaptive_law_integration.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/control/reference_regressor.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct SlotineLiParams {
  // The thesis gives no numbers for (4.16); K = 30, Lambda = 20 are its Section 6.5 gains and Gamma = I its
  // (4.17).
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, 20.0);  // one value or one per joint [1/s]
  Eigen::VectorXd k = Eigen::VectorXd::Constant(1, 30.0);       // [N m s/rad]
  Eigen::VectorXd gamma = Eigen::VectorXd::Constant(1, 1.0);    // one value or one per parameter (10n)
  double sigma = 0.0;                                           // sigma-modification
  double nu = 0.0;                                              // e1-modification
  /// Initial estimate (and prior p0), 10n entries; empty = the parameters of the model given to the
  /// controller.
  Eigen::VectorXd initial_parameters;
  AdaptiveLawIntegration integration = AdaptiveLawIntegration::current_sample_euler;

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(lambda)
                 .doc("Lambda of the sliding variable s = e' + Lambda e (4.16)")
                 .unit("1/s")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(k)
                 .doc("feedback gain K_D (4.16)")
                 .unit("N m s/rad")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(gamma)
                 .doc("adaptation gain Gamma (4.17)")
                 .shape(Shape::one_or_per_parameter)
                 .positive());
    a->Visit(NTVARM_FIELD(sigma).doc("sigma-modification").non_negative());
    a->Visit(NTVARM_FIELD(nu).doc("e1-modification").non_negative());
    a->Visit(NTVARM_FIELD(initial_parameters)
                 .doc("initial estimate (and prior); empty: the controller model's parameters")
                 .shape(Shape::per_parameter));
    a->Visit(
        NTVARM_FIELD(integration).doc("how the law is stepped over a sample (adaptive_law_integration.hpp)"));
  }
};

class SlotineLi final : public Controller {
 public:
  /// `model` supplies the kinematics (and, unless params.initial_parameters is set, the initial estimate).
  SlotineLi(const Model& model, const SlotineLiParams& params = {});

  std::string type() const override { return "slotine_li"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  Eigen::VectorXd update(const ControlInput& input) override;

  /// The parameter estimate p^ (10n).
  Eigen::VectorXd adaptive_state() const override { return estimate_; }
  void restore_adaptive_state(const Eigen::VectorXd& state) override;

  const Eigen::VectorXd& gamma() const { return gamma_; }
  const Eigen::VectorXd& lambda() const { return lambda_; }

 private:
  Model model_;
  Data data_;
  ReferenceRegressor regressor_;
  Eigen::VectorXd lambda_, k_, gamma_;
  double sigma_, nu_;
  Eigen::VectorXd prior_, estimate_;
  AdaptiveLawIntegration integration_;
  // The previous sample's leakage and drive, for previous_sample_euler.
  bool has_previous_ = false;
  Eigen::VectorXd previous_leak_, previous_forcing_;
};

}  // namespace ntvarm
