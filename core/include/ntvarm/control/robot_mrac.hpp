// Model-reference adaptive control of a manipulator (Section 5.3, law 5.27 with the sigma-modified adaptive
// law of (5.30)-(5.32)):
//   tau = Theta omega,   omega = [1; q' p(|q'|); q; r],   p(x) = sqrt(x^2 + 1),
//   Theta' = -sigma Theta - (1/alpha) P*^T e omega^T,   e = y_p - y_m = [q' - q_m'; q - q_m],
// with the reference model q_m'' + Kv q_m' + Kp q_m = r, P A_m + A_m^T P = Q (A_m = [[Kv, Kp], [-I, 0]],
// the model being y_m' = -A_m y_m + B_m r) and P* = the first block column [P11; P21] of P.
// Theta = [theta_g, Theta~_a, Theta_b] is n x (3n + 1) and is the adaptive state ("training" reuses it).
//
// Reference model: the reference input is r = q_d'' + Kv q_d' + Kp q_d, for which q_m = q_d is the model's
// exact response when it starts at q_d(0); the controller therefore takes y_m = [q_d'; q_d] directly instead
// of integrating the model (identical when the run starts on the trajectory, as in Section 5.3, and free of
// integration drift).
// Normalization: sigma = sigma_constant + sigma_scale sqrt(sigma_offset + q'^T q'); the thesis's setting
// 0.001 sqrt(0.1 + q'^T q') lies between sigma_0 + sigma_1 |q'| bounds (sigma_0 = 0.001 sqrt 0.1,
// sigma_1 = 0.001) as the proof requires.
// Discretization: the law is Theta' = -sigma Theta + F with F = -(1/alpha) P*^T e omega^T, stepped over the
// input's dt by one of control/adaptive_law_integration.hpp; the default current_sample_euler is
// Theta_k = (1 - sigma_k dt) Theta_(k-1) - dt/alpha P*^T e_k omega_k^T, then tau_k = Theta_k omega_k.
// Measured on the two-link arm (tests/control): max |e| 0.13 rad over a 2 s task with peak torques ~2200 N m,
// the torque oscillating at ~60 Hz (the adaptive loop acts like a stiff proportional gain); the same numbers
// at 0.1 ms, so this is the law and not its discretization. Training lowers the peak torque; it lowers the
// error only over longer (10 s) tasks.
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/adaptive_law_integration.hpp"
#include "ntvarm/control/controller.hpp"

namespace ntvarm {

struct RobotMracParams {
  // Section 5.3's setting.
  Eigen::VectorXd kv = Eigen::VectorXd::Constant(1, 40.0);
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 60.0);
  double alpha = 0.001;
  double sigma_scale = 0.001;
  double sigma_offset = 0.1;
  double sigma_constant = 0.0;
  double q_weight = 1.0;  // Q = q_weight I; the thesis does not say which Q it used
  AdaptiveLawIntegration integration = AdaptiveLawIntegration::current_sample_euler;

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(kv)
                 .doc("velocity gain K_v of the reference model (5.27)")
                 .unit("1/s")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(kp)
                 .doc("position gain K_p of the reference model (5.27)")
                 .unit("1/s^2")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(alpha).doc("adaptation weight alpha (the gain is 1/alpha)").positive());
    a->Visit(NTVARM_FIELD(sigma_scale)
                 .doc("sigma = sigma_scale sqrt(sigma_offset + q'^T q') + sigma_constant")
                 .non_negative());
    a->Visit(NTVARM_FIELD(sigma_offset).doc("see sigma_scale").non_negative());
    a->Visit(NTVARM_FIELD(sigma_constant).doc("see sigma_scale").non_negative());
    a->Visit(NTVARM_FIELD(q_weight).doc("Q = q_weight I of the Lyapunov equation").positive());
    a->Visit(
        NTVARM_FIELD(integration).doc("how the law is stepped over a sample (adaptive_law_integration.hpp)"));
  }
};

class RobotMrac final : public Controller {
 public:
  /// Only the number of joints is taken from the model: the law is model-free.
  RobotMrac(std::size_t dof, const RobotMracParams& params = {});

  std::string type() const override { return "robot_mrac"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  Eigen::VectorXd update(const ControlInput& input) override;

  /// Theta flattened column-major (n (3n + 1) entries).
  Eigen::VectorXd adaptive_state() const override;
  void restore_adaptive_state(const Eigen::VectorXd& state) override;

  const Eigen::MatrixXd& theta() const { return theta_; }
  const Eigen::MatrixXd& lyapunov_matrix() const { return p_; }

 private:
  std::size_t dof_;
  Eigen::VectorXd kv_, kp_;
  double alpha_, sigma_scale_, sigma_offset_, sigma_constant_;
  Eigen::MatrixXd p_;         // 2n x 2n
  Eigen::MatrixXd p_star_t_;  // P*^T, n x 2n
  Eigen::MatrixXd theta_;     // n x (3n + 1)
  AdaptiveLawIntegration integration_;
  // The previous sample's drive and leakage, for previous_sample_euler.
  bool has_previous_ = false;
  Eigen::MatrixXd previous_forcing_;
  double previous_sigma_ = 0.0;
};

}  // namespace ntvarm
