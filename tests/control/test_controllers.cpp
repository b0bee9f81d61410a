// The fixed (non-adaptive) controllers of Chapter 4 and the hold fallback, each closing the loop on the
// analytic two-link arm of Appendix A (RK4 at 1 ms, torque held over the step).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "closed_loop.hpp"
#include "ntvarm/control/computed_torque.hpp"
#include "ntvarm/control/hold_controller.hpp"
#include "ntvarm/control/model_mismatch.hpp"
#include "ntvarm/control/pd_gravity.hpp"
#include "ntvarm/control/variable_structure.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using test::ClosedLoopOptions;
using test::max_error;
using test::run_closed_loop;
using test::Sample;

const double kPi = std::numbers::pi;

Eigen::VectorXd vec2(double a, double b) { return Eigen::Vector2d(a, b); }

TEST(PdGravity, SetPointConvergesWithNonIncreasingEnergy) {
  const Model arm = builtin_robot("thesis2link");
  PdGravity pd(arm);  // Kv = 40, Kp = 400
  const JointwiseTrajectory target({HoldProfile(0.5), HoldProfile(-0.3)});
  ClosedLoopOptions opt;
  opt.duration = 8.0;
  opt.q0 = vec2(0.0, 0.0);
  opt.qd0 = vec2(0.0, 0.0);
  const auto run = run_closed_loop(pd, arm, target, opt);

  // Theorem 4.1: v = 1/2 (q'^T M q' + e^T Kp e) has v' = -q'^T Kv q' <= 0 for the continuous law. Sampled
  // with a held torque, v' = q'^T (tau_k - tau(t)) - q'^T Kv q', and tau(t) - tau_k grows about linearly over
  // the step, so one step can add at most ~1/2 dt |q'| |tau_(k+1) - tau_k|; we allow twice that (q' varies
  // within the step) plus 1e-12 for the RK4 error.
  Data data(arm);
  auto energy = [&](const Sample& s) {
    const Eigen::VectorXd e = s.q - s.desired.q;
    return 0.5 * s.qd.dot(inertia_matrix(arm, data, s.q) * s.qd) + 0.5 * 400.0 * e.squaredNorm();
  };
  double worst_excess = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < run.size(); ++k) {
    const double allowed =
        opt.dt * std::max(run[k].qd.norm(), run[k + 1].qd.norm()) * (run[k + 1].tau - run[k].tau).norm() +
        1e-12;
    const double rise = energy(run[k + 1]) - energy(run[k]);
    worst_excess = std::max(worst_excess, rise - allowed);
    ASSERT_LE(rise, allowed) << "t = " << run[k].t;
  }
  // Linearized about the set point (G cancelled exactly): M e'' + Kv e' + Kp e = 0; the slowest mode of the
  // largest inertia (lambda_max(M) < 12.2 kg m^2) decays at Kv / (2 lambda_max) > 1.6 /s, so after 8 s the
  // initial error 0.58 rad is below 0.58 e^-13 ~ 1.3e-6 rad; 1e-5 allows for the transient's amplitude
  // factor.
  const double final_error = (run.back().q - run.back().desired.q).norm();
  EXPECT_LT(final_error, 1e-5);
  std::cout << "[pd_gravity] set point: |e(8 s)| = " << final_error
            << " rad, max energy rise minus allowance = " << worst_excess << " J\n";
}

// e'' + Kv e' + Kp e = 0 with Kv = 40, Kp = 400: critically damped, omega_n = 20 rad/s.
double designed_error(double e0, double ed0, double t) {
  const double w = 20.0;
  return (e0 + (ed0 + w * e0) * t) * std::exp(-w * t);
}

TEST(ComputedTorque, ExactModelGivesTheDesignedErrorDynamics) {
  const Model arm = builtin_robot("thesis2link");
  ComputedTorque ct(arm);
  const JointwiseTrajectory traj(CosineProfile(1.0), 2);  // q_d = 1 - cos(pi t) (Section 5.3)
  ClosedLoopOptions opt;
  opt.q0 = vec2(0.1, -0.1);
  opt.qd0 = vec2(0.0, 0.0);
  const auto run = run_closed_loop(ct, arm, traj, opt);
  // With the torque held over [t_k, t_k+1) instead of following the continuous law tau(t), the exact-model
  // loop obeys e'' + Kv e' + Kp e = d with d = M^-1 (tau(t) - tau_k), |d| <= |M^-1 (tau_(k+1) - tau_k)|
  // (tau(t) about linear over a step). The impulse response of 1/(s^2 + 40 s + 400), t e^(-20 t), is positive
  // with integral 1/Kp, so the departure from the designed response is at most max|d| / Kp per joint (RK4's
  // own error, ~1e-12, is negligible).
  Data data(arm);
  double max_d = 0.0, max_d_late = 0.0;  // over the whole run, and over t >= 0.5 s
  for (std::size_t k = 0; k + 1 < run.size(); ++k) {
    const Eigen::Matrix2d m = inertia_matrix(arm, data, run[k].q);
    const double d = (m.inverse() * (run[k + 1].tau - run[k].tau)).cwiseAbs().maxCoeff();
    max_d = std::max(max_d, d);
    if (run[k].t >= 0.5) max_d_late = std::max(max_d_late, d);
  }
  const double allowed = max_d / 400.0;
  // After 1 s: disturbances older than 0.5 s are weighted by the impulse response's tail,
  // int_0.5^inf t e^(-20 t) dt = e^-10 (0.5/20 + 1/400) = 1.25e-6, and the designed transient is below
  // 0.1 * 21 * e^-20 = 4e-9.
  const double allowed_tail = max_d_late / 400.0 + 1.25e-6 * max_d + 1e-8;
  double worst = 0.0, tail = 0.0;
  for (const auto& s : run) {
    const Eigen::VectorXd e = s.desired.q - s.q;
    const double departure = std::max(std::abs(e(0) - designed_error(-0.1, 0.0, s.t)),
                                      std::abs(e(1) - designed_error(0.1, 0.0, s.t)));
    worst = std::max(worst, departure);
    if (s.t >= 1.0) tail = std::max(tail, e.cwiseAbs().maxCoeff());
  }
  std::cout << "[computed_torque] exact model: max |e - e_design| = " << worst << " rad (allowed " << allowed
            << "), max |e| after 1 s = " << tail << " rad (allowed " << allowed_tail << ")\n";
  EXPECT_LE(worst, allowed);
  EXPECT_LE(tail, allowed_tail);
}

TEST(ComputedTorque, WrongModelLeavesATrackingError) {
  const Model arm = builtin_robot("thesis2link");
  ComputedTorque exact(arm);
  ComputedTorque wrong(scale_inertial_parameters(arm, Eigen::VectorXd::Constant(1, 0.8)));
  const JointwiseTrajectory traj(CosineProfile(1.0), 2);
  ClosedLoopOptions opt;
  const double exact_error = max_error(run_closed_loop(exact, arm, traj, opt), 1.0);
  const double wrong_error = max_error(run_closed_loop(wrong, arm, traj, opt), 1.0);
  std::cout << "[computed_torque] max |e| after 1 s: exact " << exact_error
            << ", model at 0.8: " << wrong_error << " rad\n";
  // With M^ = 0.8 M etc. (7.3) gives e'' + Kv e' + Kp e = -0.2 M^-1 tau_plant / ... of order
  // 0.2 |q_d'' + M^-1 (V q' + G)| / Kp ~ 0.2 * 40 / 400 = 0.02 rad: far above the exact model's error.
  EXPECT_GT(wrong_error, 100 * exact_error);
  EXPECT_LT(wrong_error, 0.1);
}

// Bounds (4.7)-(4.9) for the two-link arm with the controller model at scale s of the plant's parameters,
// along 1 - cos(pi t) on both joints. With M^ = s M, V^ = s V, G^ = s G exactly:
//   |I - M^-1 M^| = |1 - s|                                          -> alpha
//   |q_d''| <= pi^2 sqrt 2                                           -> c1
//   |M^-1 (dV q' + dG)| = |1 - s| |M^-1 (V q' + G)|
//     <= |1 - s| (max_q |M^-1 G| + max_q |M^-1| c_V |q'|^2),  |q'|^2 <= 2 |q_d'|^2 + 2 |eps|^2 <= 4 pi^2 +
//     2|eps|^2,
// with |V(q', q) q'| <= c_V |q'|^2, c_V = m2 l1 l2 sqrt(((1 + sqrt 5)/2)^2 + 1) (from the entries of (5.36)).
struct VscBounds {
  double alpha, c1, a0, a2;
};

VscBounds derive_bounds(const Model& arm, double s) {
  Data data(arm);
  double max_minv_g = 0.0, max_minv = 0.0;
  for (int i = 0; i < 72; ++i) {
    for (int j = 0; j < 72; ++j) {
      const Eigen::Vector2d q(2 * kPi * i / 72, 2 * kPi * j / 72);
      const Eigen::Matrix2d m = inertia_matrix(arm, data, q);
      const Eigen::Matrix2d m_inv = m.inverse();  // closed form for 2 x 2
      // |M^-1| = 1 / lambda_min(M) for the symmetric positive definite M.
      const double tr = m.trace(), det = m.determinant();
      max_minv = std::max(max_minv, 2.0 / (tr - std::sqrt(tr * tr - 4.0 * det)));
      max_minv_g = std::max(max_minv_g, (m_inv * gravity_torque(arm, data, q)).norm());
    }
  }
  // A 5-degree grid can miss the maximum by a relative 1 - cos(2.5 deg) < 1e-3; add 1 %.
  max_minv *= 1.01;
  max_minv_g *= 1.01;
  const double c_v = 5.0 * 0.7 * 0.5 * std::sqrt(std::pow((1 + std::sqrt(5.0)) / 2, 2) + 1.0);
  const double d = std::abs(1.0 - s);
  return {d, kPi * kPi * std::sqrt(2.0), d * (max_minv_g + max_minv * c_v * 4 * kPi * kPi),
          d * max_minv * c_v * 2.0};
}

TEST(VariableStructure, DefaultBoundsAreTheDerivedOnes) {
  const VscBounds b = derive_bounds(builtin_robot("thesis2link"), 0.8);
  const VariableStructureParams p;
  std::cout << "[variable_structure] derived alpha " << b.alpha << " c1 " << b.c1 << " a0 " << b.a0 << " a2 "
            << b.a2 << "\n";
  EXPECT_GE(p.alpha, b.alpha - 1e-12);
  EXPECT_GE(p.c1, b.c1);
  EXPECT_GE(p.phi(0), b.a0);
  EXPECT_GE(p.phi(2), b.a2);
}

TEST(VariableStructure, DominatesTheMismatchAndBeatsComputedTorque) {
  const Model arm = builtin_robot("thesis2link");
  const Model model = scale_inertial_parameters(arm, Eigen::VectorXd::Constant(1, 0.8));
  VariableStructureParams params;
  VariableStructure vsc(model, params);
  const JointwiseTrajectory traj(CosineProfile(1.0), 2);
  ClosedLoopOptions opt;
  opt.duration = 4.0;
  opt.q0 = vec2(0.05, -0.05);
  opt.qd0 = vec2(0.0, 0.0);
  Data data(arm);
  const Eigen::MatrixXd& p = vsc.lyapunov_matrix();
  const Eigen::MatrixXd& weight = vsc.lyapunov_weight();
  std::vector<double> v, rho, eps_sq;
  double worst_eta_ratio = 0.0;
  const auto run = run_closed_loop(vsc, arm, traj, opt, [&](const Sample& s) {
    const Eigen::VectorXd& eps = vsc.last_error_state();
    v.push_back(eps.dot(p * eps));
    rho.push_back(vsc.last_bound());
    eps_sq.push_back(eps.dot(weight * eps));
    // eta of (4.6), from the true plant: e'' + Kv e' + Kp e + u with e'' = q_d'' - M^-1 (tau - V q' - G).
    const Eigen::VectorXd qdd = forward_dynamics(arm, data, s.q, s.qd, s.tau);
    const Eigen::VectorXd e = s.desired.q - s.q, ed = s.desired.qd - s.qd;
    Data model_data(model);
    const Eigen::Matrix2d m_hat = inertia_matrix(model, model_data, s.q);
    const Eigen::VectorXd commanded =
        m_hat.inverse() * (s.tau - rnea(model, model_data, s.q, s.qd, Eigen::VectorXd::Zero(2)));
    const Eigen::VectorXd u = commanded - (s.desired.qdd + 40.0 * ed + 400.0 * e);
    const Eigen::VectorXd eta = (s.desired.qdd - qdd) + 40.0 * ed + 400.0 * e + u;
    worst_eta_ratio = std::max(worst_eta_ratio, eta.norm() / vsc.last_bound());
  });
  // (4.10): |eta| <= rho along the whole run, i.e. the derived bounds hold for this plant and trajectory.
  EXPECT_LE(worst_eta_ratio, 1.0);
  // Boundary layer: V' <= -eps^T Q eps + rho delta / 2. Checked on every step with the derivative replaced
  // by the difference quotient; the allowance is the change of that right side over one step.
  const double delta = params.boundary_layer;
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const double rate = (v[k + 1] - v[k]) / opt.dt;
    const double bound_k = -eps_sq[k] + rho[k] * delta / 2,
                 bound_k1 = -eps_sq[k + 1] + rho[k + 1] * delta / 2;
    worst = std::max(worst, rate - std::max(bound_k, bound_k1));
  }
  std::cout << "[variable_structure] max |eta|/rho = " << worst_eta_ratio
            << ", max (dV/dt - bound) = " << worst << "\n";
  EXPECT_LE(worst, 0.0);

  ComputedTorque ct(model);
  const double ct_error = max_error(run_closed_loop(ct, arm, traj, opt), 1.0);
  const double vsc_error = max_error(run, 1.0);
  std::cout << "[variable_structure] max |e| after 1 s: " << vsc_error
            << " rad (computed torque, same model: " << ct_error << " rad), max |tau| "
            << test::max_torque(run, 1.0) << " N m\n";
  EXPECT_LT(vsc_error, 0.25 * ct_error);
}

TEST(HoldController, HoldsWhereItWasActivatedIgnoringTheTrajectory) {
  const Model arm = builtin_robot("thesis2link");
  HoldController hold(arm);
  Data data(arm);
  Eigen::VectorXd q = vec2(0.3, 0.2), qd = vec2(1.0, -1.0);
  ControlInput in;
  in.q = q;
  in.qd = qd;
  hold.reset(in, false);
  for (int k = 0; k < 5000; ++k) {
    in.q = q;
    in.qd = qd;
    in.dt = 1e-3;
    const Eigen::VectorXd tau = hold.update(in);  // desired fields deliberately left empty
    rk4_step(arm, data, q, qd, tau, 1e-3);
  }
  // Same linear analysis as the PD test: slowest decay > 1.6 /s; the initial kick of 1.4 rad/s moves the arm
  // by at most ~0.1 rad, so after 5 s the offset is below 0.1 e^-8 ~ 3e-5 rad.
  EXPECT_LT((q - vec2(0.3, 0.2)).norm(), 1e-4);
  EXPECT_EQ(hold.hold_position(), vec2(0.3, 0.2));
  in.q(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hold.update(in), std::invalid_argument);
}

TEST(Controllers, RejectWrongSizesAndNonFiniteInput) {
  const Model arm = builtin_robot("thesis2link");
  PdGravity pd(arm);
  ComputedTorque ct(arm);
  VariableStructure vsc(arm);
  for (Controller* c : std::initializer_list<Controller*>{&pd, &ct, &vsc}) {
    ControlInput good;
    good.q = good.qd = good.q_desired = good.qd_desired = good.qdd_desired = vec2(0.1, 0.2);
    good.dt = 1e-3;
    EXPECT_NO_THROW(c->update(good)) << c->type();
    ControlInput bad = good;
    bad.q = Eigen::VectorXd::Zero(3);
    EXPECT_THROW(c->update(bad), std::invalid_argument) << c->type();
    bad = good;
    bad.qd(1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(c->update(bad), std::invalid_argument) << c->type();
    bad = good;
    bad.qdd_desired(0) = std::numeric_limits<double>::infinity();
    EXPECT_THROW(c->update(bad), std::invalid_argument) << c->type();
    bad = good;
    bad.dt = -1e-3;
    EXPECT_THROW(c->update(bad), std::invalid_argument) << c->type();
    EXPECT_TRUE(c->adaptive_state().size() == 0);
    EXPECT_THROW(c->restore_adaptive_state(Eigen::VectorXd::Zero(1)), std::invalid_argument);
  }
  PdGravityParams p;
  p.kv = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(PdGravity(arm, p), std::invalid_argument);
  p.kv = Eigen::VectorXd::Constant(1, -1.0);
  EXPECT_THROW(PdGravity(arm, p), std::invalid_argument);
  VariableStructureParams v;
  v.alpha = 1.0;
  EXPECT_THROW(VariableStructure(arm, v), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm
