// Tests of the performance-based adaptive controller (thesis 6.11-6.13, 6.29-6.30) and of the Section 6.5
// study runner. Short horizons keep the file within a few seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ntvarm/control/performance_adaptive.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/dynamics/integrators.hpp"
#include "ntvarm/experiments/section_6_5.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using experiments::Section65Scenario;
using experiments::Section65Setting;
using experiments::section_6_5_scenarios;
using experiments::simulate_section_6_5;

constexpr double kPi = 3.14159265358979323846;

Section65Scenario scenario(Section65Setting setting, const std::string& name_prefix) {
  for (const Section65Scenario& sc : section_6_5_scenarios(setting)) {
    if (sc.name.rfind(name_prefix, 0) == 0) return sc;
  }
  throw std::runtime_error("no scenario " + name_prefix);
}

ControlInput sine_input(double t, double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  ControlInput in;
  in.time = t;
  in.dt = dt;
  in.q = q;
  in.qd = qd;
  const double w = kPi;  // 1 + sin(2 pi f t), f = 0.5
  in.q_desired = Eigen::VectorXd::Constant(2, 1.0 + std::sin(w * t));
  in.qd_desired = Eigen::VectorXd::Constant(2, w * std::cos(w * t));
  in.qdd_desired = Eigen::VectorXd::Constant(2, -w * w * std::sin(w * t));
  return in;
}

// [M(q), V_m(q), G(q)]: what A converges to (Properties 6.1, 6.3).
Eigen::MatrixXd ideal_adaptive_matrix(const Model& model, Data& data, const Eigen::VectorXd& q) {
  Eigen::MatrixXd X(2, 2 + 4 + 1);
  X.leftCols(2) = inertia_matrix(model, data, q);
  X.middleCols(2, 4) = coriolis_tensor_matrix(model, data, q);
  X.col(6) = gravity_torque(model, data, q);
  return X;
}

// The Lyapunov function of Theorem 6.1 with alpha a diagonal matrix (Section 6.4):
// L = 1/2 { s^T M s + tr[Phi alpha Phi^T] + e^T (K Lambda + Lambda K) e },  Phi = A - [M, V_m, G].
// Along the continuous closed loop (6.13)-(6.14) with tau_d = 0, by (6.18)-(6.20):
// L' = -e'^T K e' - e^T Lambda K Lambda e - sum_j alpha_j (sigma Phi_j + Gamma_j)^T Phi_j
//      + 1/2 sum_j alpha_j' |Phi_j|^2,   Gamma = sigma X + X', X = [M, V_m, G],
// so L' <= B = -e'^T K e' - e^T Lambda K Lambda e - sum_j alpha_j (sigma |Phi_j|^2 - |Gamma_j| |Phi_j|)
// (alpha' <= 0): wherever B < 0, L must decrease.
struct LyapunovSample {
  double L, L_dot, bound;
  Eigen::MatrixXd Phi;
};

LyapunovSample lyapunov(const Model& model, Data& data, const PerformanceAdaptive& c, const ControlInput& in,
                        const Eigen::VectorXd& q_true, const Eigen::VectorXd& qd_true) {
  const auto& p = c.params();
  const PerformanceAdaptiveSignals sig = performance_adaptive_signals(in, p.Lambda);
  const Eigen::MatrixXd X = ideal_adaptive_matrix(model, data, q_true);
  // X' along the motion by a central difference in q along q' (X depends on q only): error O(delta^2).
  const double delta = 1e-6;
  const Eigen::MatrixXd X_dot = (ideal_adaptive_matrix(model, data, q_true + delta * qd_true) -
                                 ideal_adaptive_matrix(model, data, q_true - delta * qd_true)) /
                                (2.0 * delta);
  const Eigen::MatrixXd M = inertia_matrix(model, data, q_true);
  const double sigma = p.sigma_0 + p.sigma_1 * qd_true.norm();
  const Eigen::VectorXd alpha = c.alpha_diagonal(c.elapsed());
  LyapunovSample out;
  out.Phi = c.adaptive_matrix() - X;
  const Eigen::MatrixXd Gamma = sigma * X + X_dot;
  const Eigen::MatrixXd KL = p.K * p.Lambda + p.Lambda * p.K;
  out.L = 0.5 * (sig.s.dot(M * sig.s) + (out.Phi * alpha.asDiagonal() * out.Phi.transpose()).trace() +
                 sig.e.dot(KL * sig.e));
  const double quadratic = sig.e_dot.dot(p.K * sig.e_dot) + sig.e.dot(p.Lambda * p.K * p.Lambda * sig.e);
  out.L_dot = -quadratic;
  out.bound = -quadratic;
  for (Eigen::Index j = 0; j < out.Phi.cols(); ++j) {
    out.L_dot -= alpha(j) * (sigma * out.Phi.col(j) + Gamma.col(j)).dot(out.Phi.col(j));
    out.bound -=
        alpha(j) * (sigma * out.Phi.col(j).squaredNorm() - Gamma.col(j).norm() * out.Phi.col(j).norm());
  }
  return out;
}

TEST(PerformanceAdaptive, LyapunovFunctionDecreasesWhereTheProofSaysItMust) {
  // Near-continuous loop: 20 kHz, exact integration of (6.13) over each sample, RK4 plant (2 steps per
  // sample), constant alpha (1/alpha_m = 1/alpha_v = 1, alpha_g = 0.0025), sigma = 0.01 + |q'|, tracking
  // 1 + sin(pi t) from rest at q = 0 with A = 0 (a large initial L).
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  PerformanceAdaptiveParams p;
  p.alpha_m = p.alpha_v = AdaptationWeight::constant(1.0);
  p.sigma_0 = 0.01;
  p.integration = AdaptiveLawIntegration::exact_hold;
  PerformanceAdaptive c(model, p);
  const double h = 5e-5;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2), qd = Eigen::VectorXd::Zero(2);
  ControlInput in = sine_input(0.0, 0.0, q, qd);
  c.reset(in, true);
  Eigen::VectorXd tau = c.update(in);
  LyapunovSample prev = lyapunov(model, data, c, in, q, qd);
  Eigen::MatrixXd prev_A = c.adaptive_matrix(), prev_A_dot = Eigen::MatrixXd::Zero(2, 7);
  const double L0 = prev.L;
  int judged = 0, decreased = 0;
  double worst_identity_ratio = 0.0;
  for (int k = 1; k <= 20000; ++k) {  // 1 s
    for (int j = 0; j < 2; ++j) rk4_step(model, data, q, qd, tau, 0.5 * h);
    in = sine_input(k * h, h, q, qd);
    const Eigen::VectorXd prev_tau = tau;
    const PerformanceAdaptiveSignals prev_sig = c.last_signals();
    tau = c.update(in);
    const LyapunovSample now = lyapunov(model, data, c, in, q, qd);
    const Eigen::MatrixXd A_dot = (c.adaptive_matrix() - prev_A) / h;
    // The sampled loop differs from the continuous one by the hold: over a sample the applied torque and
    // A' are off by about half their change, which changes L by at most h/2 (|s| |d tau| + sum_j alpha_j
    // |Phi_j| |d A'_j|); twice that plus the trapezoid rule's O(h^3) remainder bounds |dL - h/2 (L'_k +
    // L'_k+1)|.
    const Eigen::VectorXd alpha = c.alpha_diagonal(c.elapsed());
    double hold = prev_sig.s.norm() * (tau - prev_tau).norm();
    for (Eigen::Index j = 0; j < 7; ++j)
      hold += alpha(j) * now.Phi.col(j).norm() * (A_dot - prev_A_dot).col(j).norm();
    const double tolerance = h * hold + 1e-9 * (1.0 + now.L);
    const double dL = now.L - prev.L;
    const double identity_error = std::abs(dL - 0.5 * h * (prev.L_dot + now.L_dot));
    if (k > 1) {  // the first interval has no A' history for the hold estimate
      ASSERT_LE(identity_error, tolerance) << "t = " << k * h << " dL = " << dL;
      worst_identity_ratio = std::max(worst_identity_ratio, identity_error / tolerance);
      if (std::max(prev.bound, now.bound) * h < -tolerance) {
        ++judged;
        if (dL < 0.0) ++decreased;
      }
    }
    prev = now;
    prev_A = c.adaptive_matrix();
    prev_A_dot = A_dot;
  }
  EXPECT_EQ(decreased, judged);
  EXPECT_GT(judged, 1000) << "the bound was negative too rarely to test anything";
  EXPECT_LT(prev.L, 0.5 * L0);  // ultimately bounded: L fell from its large start-up value
  RecordProperty("judged_intervals", judged);
  RecordProperty("worst_identity_ratio", std::to_string(worst_identity_ratio));
}

TEST(PerformanceAdaptive, SlowTrackingAtTheThesisRateStaysBounded) {
  // 6.5.3, f = 0.5, literal setting (500 Hz, forward Euler). The thesis gives no number; the bound 0.05 rad
  // (5 % of the 1 rad amplitude) is what "tracks well" is taken to mean. Measured: 0.0353 / 0.0085 rad.
  Section65Scenario sc = scenario(Section65Setting::literal, "6.5.3 tracking 1+sin(2 pi f t) f=0.5");
  sc.duration = 4.0;
  const auto run = simulate_section_6_5(sc);
  ASSERT_TRUE(run.summary.stable);
  EXPECT_LT(run.summary.max_abs_error_after_transient(0), 0.05);
  EXPECT_LT(run.summary.max_abs_error_after_transient(1), 0.05);
  EXPECT_EQ(run.size(), 2001u);
  RecordProperty("max_e1", std::to_string(run.summary.max_abs_error_after_transient(0)));
  RecordProperty("max_e2", std::to_string(run.summary.max_abs_error_after_transient(1)));
}

TEST(PerformanceAdaptive, LiteralSettingDivergesWhereThePrototypeDid) {
  // Recorded finding (NOTES): at 500 Hz with forward Euler the 45 degree step diverges for 1/alpha = 10 and
  // converges for 1/alpha = 0.5; the 5 kHz reproducing configuration converges for 1/alpha = 10.
  Section65Scenario bad = scenario(Section65Setting::literal, "6.5.1 step 1/alpha_m=1/alpha_v=10");
  bad.duration = 0.5;
  EXPECT_FALSE(simulate_section_6_5(bad).summary.stable);
  Section65Scenario good = scenario(Section65Setting::literal, "6.5.1 step 1/alpha_m=1/alpha_v=0.50");
  good.duration = 1.5;
  const auto g = simulate_section_6_5(good);
  ASSERT_TRUE(g.summary.stable);
  EXPECT_LT(g.summary.max_abs_error_after_transient.maxCoeff(), 0.1);
  Section65Scenario fixed = scenario(Section65Setting::reproducing, "6.5.1 step 1/alpha_m=1/alpha_v=10");
  fixed.duration = 1.5;
  const auto f = simulate_section_6_5(fixed);
  ASSERT_TRUE(f.summary.stable);
  EXPECT_LT(f.summary.max_abs_error_after_transient.maxCoeff(), 0.1);
}

TEST(PerformanceAdaptive, LargerFeedbackGainIsBetter) {
  // 6.5.2 in the reproducing configuration (5 kHz): error 1 s after the step falls with K
  // (measured 0.045 rad at K = 10, 0.008 rad at K = 100); in the literal one K = 10 diverges.
  double error_k10 = 0.0, error_k100 = 0.0;
  for (double k : {10.0, 100.0}) {
    Section65Scenario sc =
        scenario(Section65Setting::reproducing, "6.5.2 step K=" + std::to_string(int(k)) + "I");
    sc.duration = 1.5;
    const auto run = simulate_section_6_5(sc);
    ASSERT_TRUE(run.summary.stable) << sc.name;
    (k == 10.0 ? error_k10 : error_k100) = run.summary.max_abs_error_after_transient.maxCoeff();
  }
  EXPECT_GT(error_k10, 2.0 * error_k100);
  Section65Scenario lit = scenario(Section65Setting::literal, "6.5.2 step K=10I");
  lit.duration = 0.5;
  EXPECT_FALSE(simulate_section_6_5(lit).summary.stable);
}

TEST(PerformanceAdaptive, PayloadChangeStaysStable) {
  // 6.5.4 literal: m2 5 -> 10 kg at 2 s ("the beginning of the third second"), judged from 2 s on. Bound
  // 0.1 rad, the claim's (5 % of the 2 rad motion).
  Section65Scenario sc = scenario(Section65Setting::literal, "6.5.4");
  sc.duration = 5.0;
  const auto run = simulate_section_6_5(sc);
  ASSERT_TRUE(run.summary.stable);
  EXPECT_LT(run.summary.max_abs_error_after_transient.maxCoeff(), 0.1);
  // The heavier link needs more torque after the change: the torque RMS from 2 s on exceeds the 5 kg run's.
  Section65Scenario same = sc;
  same.payload_change_time = std::numeric_limits<double>::infinity();
  const auto light = simulate_section_6_5(same);
  EXPECT_GT(run.summary.torque_rms_after_transient(1), 1.2 * light.summary.torque_rms_after_transient(1));
}

TEST(PerformanceAdaptive, NoisyFeedbackStaysBounded) {
  // 6.5.5 literal (500 Hz, uniform +-0.1 noise on all four channels, sigma = 0.001 + |q'_n|). The true
  // error must stay below the noise amplitude after the transient; measured 0.054 (f = 0.5), 0.044 (f = 2).
  for (const char* name :
       {"6.5.5 noise +-0.1, 1-cos(f pi t) f=0.5", "6.5.5 noise +-0.1, 1-cos(f pi t) f=2"}) {
    Section65Scenario sc = scenario(Section65Setting::literal, name);
    sc.duration = 4.0;
    const auto run = simulate_section_6_5(sc);
    ASSERT_TRUE(run.summary.stable) << name;
    EXPECT_LT(run.summary.max_abs_error_after_transient.maxCoeff(), 0.1) << name;
    // The controller really saw noise: measured minus true position reaches most of the amplitude.
    double max_noise = 0.0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      max_noise = std::max(max_noise, std::abs(run.column("q_measured_0")[k] - run.column("q_0")[k]));
    }
    EXPECT_GT(max_noise, 0.09);
    EXPECT_LE(max_noise, 0.1);
  }
}

TEST(PerformanceAdaptive, AdaptiveStateRoundTrip) {
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  PerformanceAdaptive a(model), b(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2), qd = Eigen::VectorXd::Zero(2);
  a.reset(sine_input(0.0, 0.0, q, qd), true);
  Eigen::VectorXd tau;
  for (int k = 0; k < 200; ++k) {
    tau = a.update(sine_input(k * 0.002, k == 0 ? 0.0 : 0.002, q, qd));
    for (int j = 0; j < 10; ++j) rk4_step(model, data, q, qd, tau, 0.0002);
  }
  const Eigen::VectorXd state = a.adaptive_state();
  ASSERT_EQ(state.size(), 14);
  EXPECT_GT(state.norm(), 0.0);
  b.restore_adaptive_state(state);
  EXPECT_EQ(b.adaptive_state(), state);
  // The same input from the same state gives the same torque (first update after reset integrates nothing).
  a.reset(sine_input(0.4, 0.0, q, qd), false);
  b.reset(sine_input(0.4, 0.0, q, qd), false);
  EXPECT_EQ(a.update(sine_input(0.4, 0.0, q, qd)), b.update(sine_input(0.4, 0.0, q, qd)));
  // reset with clear_adaptation returns to the initial (zero) matrix.
  b.reset(sine_input(0.0, 0.0, q, qd), true);
  EXPECT_EQ(b.adaptive_state().norm(), 0.0);
  EXPECT_THROW(b.restore_adaptive_state(Eigen::VectorXd::Zero(13)), std::invalid_argument);
  Eigen::VectorXd bad = state;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(b.restore_adaptive_state(bad), std::invalid_argument);
  EXPECT_EQ(b.adaptive_state().norm(), 0.0);  // a rejected restore changes nothing
}

TEST(PerformanceAdaptive, RejectsBadInputAndParameters) {
  PerformanceAdaptive c(2);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(2);
  ControlInput ok = sine_input(0.0, 0.0, z, z);
  EXPECT_NO_THROW(c.update(ok));
  ControlInput nan = ok;
  nan.q(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.update(nan), std::invalid_argument);
  ControlInput wrong = ok;
  wrong.qd = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(c.update(wrong), std::invalid_argument);
  ControlInput negative = ok;
  negative.dt = -0.001;
  EXPECT_THROW(c.update(negative), std::invalid_argument);
  ControlInput stuck = ok;  // dt > 0 but the same time as the last update
  stuck.dt = 0.002;
  EXPECT_THROW(c.update(stuck), std::invalid_argument);

  PerformanceAdaptiveParams p;
  p.K = Eigen::MatrixXd::Identity(2, 2) * -1.0;
  EXPECT_THROW(PerformanceAdaptive(2, p), std::invalid_argument);
  p = {};
  p.Lambda = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(PerformanceAdaptive(2, p), std::invalid_argument);
  p = {};
  p.alpha_g = AdaptationWeight::constant(0.0);
  EXPECT_THROW(PerformanceAdaptive(2, p), std::invalid_argument);
  p = {};
  p.initial_A = Eigen::MatrixXd::Zero(2, 6);
  EXPECT_THROW(PerformanceAdaptive(2, p), std::invalid_argument);
  p = {};
  p.torque_limit = 0.0;
  EXPECT_THROW(PerformanceAdaptive(2, p), std::invalid_argument);
  EXPECT_THROW(PerformanceAdaptive(0), std::invalid_argument);
  EXPECT_THROW(parse_adaptive_law_integration("euler"), std::invalid_argument);
  EXPECT_EQ(parse_adaptive_law_integration("exact_hold"), AdaptiveLawIntegration::exact_hold);

  Section65Scenario sc = scenario(Section65Setting::literal, "6.5.3");
  sc.control_rate = 0.0;
  EXPECT_THROW(simulate_section_6_5(sc), std::invalid_argument);
  EXPECT_THROW(experiments::run_section_6_5(Section65Setting::literal, "6.9"), std::invalid_argument);
}

TEST(PerformanceAdaptive, ControlLawAndTorqueLimit) {
  // tau = -K s + A zeta (6.12) with zeta = [psi'; q' (x) psi; 1], checked against a hand computation.
  PerformanceAdaptiveParams p;
  p.initial_A = Eigen::MatrixXd::Constant(2, 7, 0.5);
  PerformanceAdaptive c(2, p);
  ControlInput in;
  in.q = Eigen::Vector2d(0.1, -0.2);
  in.qd = Eigen::Vector2d(0.3, 0.4);
  in.q_desired = Eigen::Vector2d(0.0, 0.0);
  in.qd_desired = Eigen::Vector2d(1.0, 0.0);
  in.qdd_desired = Eigen::Vector2d(0.0, 2.0);
  const Eigen::Vector2d e = in.q - in.q_desired, e_dot = in.qd - in.qd_desired;
  const Eigen::Vector2d s = e_dot + 20.0 * e, psi = in.qd_desired - 20.0 * e;
  const Eigen::Vector2d psi_dot = in.qdd_desired - 20.0 * e_dot;
  Eigen::VectorXd zeta(7);
  zeta << psi_dot, in.qd(0) * psi, in.qd(1) * psi, 1.0;
  const Eigen::VectorXd expected = -30.0 * s + p.initial_A * zeta;
  EXPECT_LT((c.update(in) - expected).norm(), 1e-12 * (1.0 + expected.norm()));
  p.torque_limit = 1.0;
  PerformanceAdaptive limited(2, p);
  const Eigen::VectorXd tau = limited.update(in);
  EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((limited.last_unclamped_torque() - expected).norm(), 1e-12 * (1.0 + expected.norm()));
}

TEST(PerformanceAdaptive, DiscretizationsAgreeAtAHighRate) {
  // The four integrations of (6.13) differ by O(h) per unit time; at 20 kHz over 0.5 s of slow tracking
  // they must give the same trajectory to well under the error scale (~0.1 rad during the transient).
  std::vector<double> final_errors;
  for (auto integration : adaptive_law_integrations()) {
    Section65Scenario sc = scenario(Section65Setting::literal, "6.5.3 tracking 1+sin(2 pi f t) f=0.5");
    sc.controller.integration = integration;
    sc.control_rate = 20000.0;
    sc.plant_substeps = 1;
    sc.duration = 0.5;
    const auto run = simulate_section_6_5(sc);
    ASSERT_TRUE(run.summary.stable);
    final_errors.push_back(run.column("error_0").back());
  }
  for (std::size_t i = 0; i + 1 < final_errors.size(); ++i)
    EXPECT_NEAR(final_errors[i], final_errors.back(), 2e-3);
}

TEST(AdaptiveLawIntegration, OneStepAgainstTheClosedForms) {
  // X' = -c X + F from X0 with c, F held: X(h) = e^{-ch} X0 + (1 - e^{-ch})/c F (the oracle). Exact hold
  // matches it to rounding; implicit Euler is (X0 + h F)/(1 + h c); the explicit Euler steps are X0 + h(F - c
  // X0).
  const double h = 0.01, c = 30.0, x0 = 2.0, f = -5.0;
  const double exact = std::exp(-c * h) * x0 + (1.0 - std::exp(-c * h)) / c * f;
  const auto step = [&](AdaptiveLawIntegration i) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Constant(1, 1, x0);
    step_leaky_law(i, h, c, Eigen::MatrixXd::Constant(1, 1, f), x);
    Eigen::VectorXd v = Eigen::VectorXd::Constant(1, x0);
    step_leaky_law(i, h, Eigen::VectorXd::Constant(1, c), Eigen::VectorXd::Constant(1, f), v);
    EXPECT_DOUBLE_EQ(x(0, 0), v(0));  // the per-entry form is the same step
    return x(0, 0);
  };
  EXPECT_NEAR(step(AdaptiveLawIntegration::exact_hold), exact, 1e-14);
  EXPECT_NEAR(step(AdaptiveLawIntegration::implicit_euler), (x0 + h * f) / (1.0 + h * c), 1e-14);
  EXPECT_NEAR(step(AdaptiveLawIntegration::current_sample_euler), x0 + h * (f - c * x0), 1e-14);
  EXPECT_NEAR(step(AdaptiveLawIntegration::previous_sample_euler), x0 + h * (f - c * x0), 1e-14);
  EXPECT_EQ(parse_adaptive_law_integration("forward_euler"), AdaptiveLawIntegration::previous_sample_euler);
  EXPECT_EQ(adaptive_law_integration_from_code(3), AdaptiveLawIntegration::current_sample_euler);
  EXPECT_THROW(adaptive_law_integration_from_code(4), std::invalid_argument);
  for (auto i : adaptive_law_integrations()) EXPECT_EQ(parse_adaptive_law_integration(to_string(i)), i);
}

TEST(PerformanceAdaptive, PreviousSampleEulerLagsTheCurrentSampleByOneSample) {
  // Without leakage and from A = 0, after updates at samples a and b the single integrating step has used
  // sample a's s, zeta (previous-sample Euler) or sample b's (current-sample Euler): A = -h s zeta^T of that
  // sample, computed here from performance_adaptive_signals (checked by hand in ControlLawAndTorqueLimit).
  ControlInput a;
  a.q = Eigen::Vector2d(0.1, -0.2);
  a.qd = Eigen::Vector2d(0.0, 0.0);
  a.q_desired = a.qd_desired = a.qdd_desired = Eigen::Vector2d::Zero();
  ControlInput b = a;
  b.q = Eigen::Vector2d(-0.3, 0.5);
  b.time = a.time + 0.002;
  b.dt = 0.002;
  PerformanceAdaptiveParams p;
  p.alpha_m = p.alpha_v = p.alpha_g = AdaptationWeight::constant(1.0);
  p.sigma_1 = 0.0;  // no leakage: each step adds -h s zeta^T exactly
  p.integration = AdaptiveLawIntegration::previous_sample_euler;
  PerformanceAdaptive previous(2, p);
  p.integration = AdaptiveLawIntegration::current_sample_euler;
  PerformanceAdaptive current(2, p);
  for (PerformanceAdaptive* c : {&previous, &current}) {
    c->update(a);
    c->update(b);
  }
  const auto drive = [&](const ControlInput& in) {
    const PerformanceAdaptiveSignals sig =
        performance_adaptive_signals(in, 20.0 * Eigen::MatrixXd::Identity(2, 2));
    return Eigen::MatrixXd(-0.002 * sig.s * sig.zeta.transpose());
  };
  EXPECT_LT((previous.adaptive_matrix() - drive(a)).norm(), 1e-14);
  EXPECT_LT((current.adaptive_matrix() - drive(b)).norm(), 1e-14);
}

}  // namespace
}  // namespace ntvarm
