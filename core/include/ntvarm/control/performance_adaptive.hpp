// The performance-based adaptive controller of the thesis's Chapter 6 (6.11-6.13, noisy form 6.29-6.30).
//
//   e = q - q_d,  s = e' + Lambda e,  psi = q_d' - Lambda e,  psi' = q_d'' - Lambda e'            (6.2)
//   zeta = [psi; [q' psi]; 1],  [q' psi]_(j n + k) = q'_j psi_k  (the Kronecker product q' (x) psi) (6.11)
//   tau = -K s + A zeta,  A = [A_M, A_V, A_G]  (n x n, n x n^2, n x 1)                            (6.12)
//   A' = -sigma A - s zeta^T alpha^-1,  sigma = sigma_0 + sigma_1 |q'|                           (6.13)
//
// A needs no model of the robot: it converges towards [M(q), V_m(q), G(q)] (Properties 6.1, 6.3), the
// bounded parts of the dynamics. alpha is a positive diagonal matrix with one value per column block
// (alpha_m for A_M, alpha_v for A_V, alpha_g for A_G, Section 6.4), each a time-varying gain
// alpha(t) = alpha_0 + alpha_1 exp(-t/T) (Section 6.4) whose clock starts at reset(). With noisy feedback
// the same equations run on the measured q_n, q'_n (6.29-6.30): nothing changes in the controller.
//
// Discretization (the law is continuous; the thesis samples it at 500 Hz and does not say how it was
// integrated). Between two samples the torque is held; (6.13) is X' = -sigma A - s zeta^T alpha^-1, stepped
// by one of the four readings of control/adaptive_law_integration.hpp (default previous_sample_euler, a
// fixed-step Euler simulation of the closed loop in which the torque of sample k uses A_k, which has not yet
// seen s_k; current_sample_euler, implicit_euler and exact_hold all use sample k's s, zeta, sigma, alpha).
// The adaptive loop behaves like an integral action of gain |zeta|^2 / (alpha m) (m an inertia): its
// natural frequency sqrt(|zeta|^2/(alpha m)) reaches 10^3 rad/s in a 45 degree step, beyond what a
// 500 Hz sample-and-hold can follow. The optional normalization divides the gradient term by
// (1 + |zeta|^2 / zeta_ref^2), which caps that frequency (a standard normalized gradient law, Ioannou &
// Sun ch. 4; not in the thesis; zeta_ref = infinity disables it). The optional torque limit clamps each
// joint torque (the adaptive law still uses the unclamped s, zeta, as the thesis's law does).
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <utility>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/adaptive_law_integration.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// alpha(t) = steady + transient * exp(-t / time_constant) (Section 6.4). The adaptation gain is 1/alpha.
struct AdaptationWeight {
  double steady = 1.0;         // alpha_0 > 0
  double transient = 0.0;      // alpha_1 >= 0
  double time_constant = 1.0;  // T > 0 (irrelevant when transient = 0)

  static AdaptationWeight constant(double alpha) { return {alpha, 0.0, 1.0}; }
  double value(double t) const;
  double derivative(double t) const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(steady).doc("alpha_0").positive());
    a->Visit(NTVARM_FIELD(transient).doc("alpha_1").non_negative());
    a->Visit(NTVARM_FIELD(time_constant).doc("T").unit("s").positive());
  }
};

struct PerformanceAdaptiveParams {
  // Gains; an empty matrix means the thesis's default 30 I (K) and 20 I (Lambda) of Section 6.5.
  // Both must be symmetric positive definite.
  Eigen::MatrixXd K;
  Eigen::MatrixXd Lambda;
  // Defaults: alpha_m = alpha_v = 0.1 + 100 exp(-t/0.1) (6.5.3-6.5.5), alpha_g = 0.0025 (6.5.1, 6.5.3).
  AdaptationWeight alpha_m{0.1, 100.0, 0.1};
  AdaptationWeight alpha_v{0.1, 100.0, 0.1};
  AdaptationWeight alpha_g = AdaptationWeight::constant(0.0025);
  // sigma = sigma_0 + sigma_1 |q'| (6.13); the thesis's experiments use sigma = |q'| (sigma_0 = 0, which its
  // proof excludes; allowed here because Section 6.5 uses it) and 0.001 + |q'_n| with noise (6.5.5).
  double sigma_0 = 0.0;
  double sigma_1 = 1.0;
  // Initial A = [A_M, A_V, A_G], n x (n + n^2 + 1); empty means all zeros (Section 6.5).
  Eigen::MatrixXd initial_A;
  AdaptiveLawIntegration integration = AdaptiveLawIntegration::previous_sample_euler;
  double zeta_reference = std::numeric_limits<double>::infinity();  // normalization off by default
  double torque_limit = std::numeric_limits<double>::infinity();    // per joint [N m], off by default

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(config::field("k", &K)
                 .doc("K of (6.12), as its diagonal; empty: 30 I (Section 6.5)")
                 .shape(Shape::diagonal)
                 .positive());
    a->Visit(config::field("lambda", &Lambda)
                 .doc("Lambda of (6.2), as its diagonal; empty: 20 I (Section 6.5)")
                 .unit("1/s")
                 .shape(Shape::diagonal)
                 .positive());
    a->Visit(NTVARM_FIELD(alpha_m).doc(
        "weight of A_M: alpha(t) = steady + transient exp(-t / time_constant) (Section 6.4)"));
    a->Visit(NTVARM_FIELD(alpha_v).doc("weight of A_V, as alpha_m"));
    a->Visit(NTVARM_FIELD(alpha_g).doc("weight of A_G, as alpha_m"));
    a->Visit(NTVARM_FIELD(sigma_0).doc("sigma = sigma_0 + sigma_1 |q'| (6.13)").non_negative());
    a->Visit(NTVARM_FIELD(sigma_1).doc("see sigma_0").unit("s/rad").non_negative());
    a->Visit(NTVARM_FIELD(initial_A)
                 .doc("initial A = [A_M, A_V, A_G]; empty: zero (Section 6.5)")
                 .flattened([](std::size_t n) { return n + n * n + 1; }, "n + n^2 + 1"));
    a->Visit(
        NTVARM_FIELD(integration).doc("how (6.13) is stepped over a sample (adaptive_law_integration.hpp)"));
    a->Visit(NTVARM_FIELD(zeta_reference)
                 .doc("normalization of the gradient by 1 + |zeta|^2 / zeta_reference^2; inf: off")
                 .positive()
                 .allow_infinite());
    a->Visit(NTVARM_FIELD(torque_limit)
                 .doc("per-joint torque clamp; inf: off")
                 .unit("N m")
                 .positive()
                 .allow_infinite());
  }
};

/// The error signals of (6.11) for one sample.
struct PerformanceAdaptiveSignals {
  Eigen::VectorXd e, e_dot, s, psi, psi_dot, zeta;
};

/// Computes e, e', s, psi, psi', zeta from the measured state and the desired trajectory (sizes checked).
PerformanceAdaptiveSignals performance_adaptive_signals(const ControlInput& input,
                                                        const Eigen::MatrixXd& Lambda);

class PerformanceAdaptive : public Controller {
 public:
  /// Throws std::invalid_argument for dof = 0, non-SPD or wrongly sized K/Lambda/initial_A, non-positive
  /// alpha, negative sigma coefficients, a non-positive zeta_reference or torque_limit.
  PerformanceAdaptive(std::size_t dof, PerformanceAdaptiveParams params = {});
  PerformanceAdaptive(const Model& model, PerformanceAdaptiveParams params = {});

  std::string type() const override { return "performance_adaptive"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  /// The first update after construction or reset starts the alpha(t) clock at input.time and does not
  /// integrate the law (dt is ignored). Throws std::invalid_argument for wrong sizes, non-finite values, a
  /// negative dt or a dt > 0 whose time does not advance.
  Eigen::VectorXd update(const ControlInput& input) override;

  /// A flattened column-major (n x (n + n^2 + 1)).
  Eigen::VectorXd adaptive_state() const override;
  void restore_adaptive_state(const Eigen::VectorXd& state) override;

  std::size_t dof() const { return dof_; }
  const PerformanceAdaptiveParams& params() const { return params_; }
  const Eigen::MatrixXd& adaptive_matrix() const { return A_; }
  /// Diagonal of alpha (one entry per column of A) at time t since the clock started.
  Eigen::VectorXd alpha_diagonal(double t) const;
  /// The signals and the unclamped torque of the last update.
  const PerformanceAdaptiveSignals& last_signals() const { return last_; }
  const Eigen::VectorXd& last_unclamped_torque() const { return last_unclamped_torque_; }
  /// Time since the alpha(t) clock started (the first update after reset).
  double elapsed() const { return elapsed_; }

 private:
  void check_input(const ControlInput& input) const;
  void integrate_law(double h, const PerformanceAdaptiveSignals& sig, double sigma, double t);

  std::size_t dof_;
  PerformanceAdaptiveParams params_;
  Eigen::MatrixXd A_;
  bool started_ = false;
  double start_time_ = 0.0;
  double last_time_ = 0.0;
  double elapsed_ = 0.0;
  // Kept for previous-sample Euler, which integrates over [t_{k-1}, t_k] with the values of sample k-1.
  PerformanceAdaptiveSignals last_;
  double last_sigma_ = 0.0;
  double last_elapsed_ = 0.0;
  Eigen::VectorXd last_unclamped_torque_;
};

}  // namespace ntvarm
