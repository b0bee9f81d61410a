// Variable-structure control of Spong and Vidyasagar (4.4)-(4.11): computed torque with a wrong model plus a
// switching term u that dominates the mismatch eta of (4.6):
//   tau = M^(q) (q_d'' + Kv e' + Kp e + u) + V^ q' + G^,   e = q_d - q,  eps = [e'; e],
//   u = rho(eps, t) w / |w|,   w = B^T P eps,   P A + A^T P = -Q,  Q = diag(I, Kp),
//   rho = [alpha c1 + alpha |K| |eps| + phi(eps)] / (1 - alpha),  phi = a0 + a1 |eps| + a2 |eps|^2,
// where alpha >= |I - M^-1 M^| (4.8), c1 >= sup |q_d''| (4.7) and phi >= |M^-1 (dV q' + dG)| (4.9) are bounds
// the user must supply for the plant at hand.
// Q is free in the thesis; Q = diag(I, Kp) makes w = (1/Kv) (e' + (Kv/2) e) per joint (diagonal gains), a
// sliding-type variable weighting position like velocity. (Q = I would give w ~ (e' + e/10)/Kv with these
// gains, so that the switching term would add almost only damping.)
// Boundary layer (the "linear area" of the chapter's introduction): for |w| < delta, u = rho w / delta, so u
// is continuous; then V = eps^T P eps obeys V' <= -eps^T Q eps + rho delta / 2 and eps ends in the level set
// of V that contains {lambda_min(Q) |eps|^2 <= rho delta / 2}. delta = 0 is the ideal (discontinuous) law.
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct VariableStructureParams {
  // The thesis gives no numbers for (4.4); the gains are those of Section 7.5 and the bounds are the ones
  // derived in tests/control for the two-link arm of Appendix A with a controller model at 0.8 of the
  // plant's inertial parameters (alpha = 0.2 exactly) tracking 1 - cos(pi t) (|q_d''| <= pi^2 sqrt 2).
  Eigen::VectorXd kv = Eigen::VectorXd::Constant(1, 40.0);
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 400.0);
  double alpha = 0.2;                                      // bound on |I - M^-1 M^|, must be < 1 (4.8)
  double c1 = 13.96;                                       // bound on |q_d''| (4.7)
  Eigen::Vector3d phi = Eigen::Vector3d(61.3, 0.0, 2.83);  // a0, a1, a2 of phi(eps) (4.9)
  // delta on |w|; 0 = pure switching. Inside the layer u adds rho / (delta Kv) to Kv (and Kv/2 times that to
  // Kp): with rho ~ 80 here, delta = 0.005 adds 400 /s, i.e. 0.4 per 1 ms sample, inside the sampled-data
  // stability limit (about 2).
  double boundary_layer = 0.005;

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(kv).doc("velocity gain K_v").unit("1/s").shape(Shape::one_or_per_joint).positive());
    a->Visit(
        NTVARM_FIELD(kp).doc("position gain K_p").unit("1/s^2").shape(Shape::one_or_per_joint).positive());
    a->Visit(NTVARM_FIELD(alpha).doc("bound on |I - M^-1 M^| (4.8)").min(0.0).max(1.0, true));
    a->Visit(NTVARM_FIELD(c1).doc("bound on |q_d''| (4.7)").unit("rad/s^2").non_negative());
    a->Visit(NTVARM_FIELD(phi).doc("a0, a1, a2 of phi(eps) (4.9)").non_negative());
    a->Visit(
        NTVARM_FIELD(boundary_layer).doc("boundary layer delta on |w|; 0: pure switching").non_negative());
  }
};

class VariableStructure final : public Controller {
 public:
  VariableStructure(const Model& controller_model, const VariableStructureParams& params = {});

  std::string type() const override { return "variable_structure"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  Eigen::VectorXd update(const ControlInput& input) override;

  const Eigen::MatrixXd& lyapunov_matrix() const { return p_; }
  const Eigen::MatrixXd& lyapunov_weight() const { return q_; }
  /// Diagnostics of the last update: rho(eps, t), |w| and eps.
  double last_bound() const { return last_rho_; }
  double last_switching_norm() const { return last_w_norm_; }
  const Eigen::VectorXd& last_error_state() const { return last_eps_; }

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd kv_, kp_;
  double alpha_, c1_;
  Eigen::Vector3d phi_;
  double boundary_layer_;
  double gain_norm_;  // |[Kv Kp]| (spectral norm)
  Eigen::MatrixXd p_, q_;
  double last_rho_ = 0.0, last_w_norm_ = 0.0;
  Eigen::VectorXd last_eps_;
};

}  // namespace ntvarm
