// The adaptive controllers (5.27, 4.16-4.17, 7.2) on the two-link arm of Appendix A, RK4 at 1 ms with the
// torque held over the step.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "closed_loop.hpp"
#include "ntvarm/control/computed_torque.hpp"
#include "ntvarm/control/reference_regressor.hpp"
#include "ntvarm/control/robot_mrac.hpp"
#include "ntvarm/control/self_tuning_computed_torque.hpp"
#include "ntvarm/control/slotine_li.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using test::ClosedLoopOptions;
using test::max_error;
using test::max_torque;
using test::run_closed_loop;
using test::Sample;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ReferenceRegressor, TimesParametersIsPassivityRnea) {
  for (const std::string name : {"thesis2link", "puma560"}) {
    const Model model = builtin_robot(name);
    Data data(model);
    ReferenceRegressor y(model);
    const auto n = static_cast<Eigen::Index>(model.dof());
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = Eigen::VectorXd::Random(n), qd = Eigen::VectorXd::Random(n),
                            vr = Eigen::VectorXd::Random(n), ar = Eigen::VectorXd::Random(n);
      const Eigen::VectorXd lhs = y.compute(model, data, q, qd, vr, ar) * inertial_parameters(model);
      const Eigen::VectorXd rhs = passivity_rnea(model, data, q, qd, vr, ar);
      // Both are sums of O(10) products of O(10) numbers: agreement to 1e-10 relative is round-off.
      EXPECT_LT((lhs - rhs).norm(), 1e-10 * (1.0 + rhs.norm())) << name;
      // With v_r = q', a_r = q'' it is the ordinary regressor.
      const Eigen::VectorXd plain = regressor(model, data, q, qd, ar) * inertial_parameters(model);
      const Eigen::VectorXd same = y.compute(model, data, q, qd, qd, ar) * inertial_parameters(model);
      EXPECT_LT((plain - same).norm(), 1e-10 * (1.0 + plain.norm())) << name;
    }
    EXPECT_THROW(y.compute(model, data, Eigen::VectorXd::Zero(n + 1), Eigen::VectorXd::Zero(n),
                           Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)),
                 std::invalid_argument);
  }
}

// Section 5.3: MRAC (5.27), Kv = 40, Kp = 60, sigma = 0.001 sqrt(0.1 + q'^T q'), alpha = 0.001, all Theta =
// 0, q_d = 1 - cos(pi t) on both joints, starting at rest on the trajectory. "Training": the next run of the
// same task starts from the Theta saved at the end of the previous one. The thesis does not give the length
// of a task; tasks are whole periods of q_d so that each run starts where the last ended.
struct TrainingResult {
  std::vector<double> error, torque;
  Eigen::VectorXd theta;
};

TrainingResult train(double task_length, int runs) {
  const Model arm = builtin_robot("thesis2link");
  const JointwiseTrajectory traj(CosineProfile(1.0), 2);
  ClosedLoopOptions opt;
  opt.duration = task_length;
  TrainingResult r;
  Eigen::VectorXd saved;
  for (int i = 0; i < runs; ++i) {
    RobotMrac mrac(2);
    if (saved.size()) mrac.restore_adaptive_state(saved);
    const auto run = run_closed_loop(mrac, arm, traj, opt);
    saved = mrac.adaptive_state();
    r.error.push_back(max_error(run, 0.0));
    r.torque.push_back(max_torque(run));
  }
  r.theta = saved;
  return r;
}

TEST(RobotMrac, Section53TrackingAndTraining) {
  const TrainingResult shortest = train(2.0, 3), longer = train(10.0, 3);
  for (const auto* r : {&shortest, &longer}) {
    std::cout << "[robot_mrac] task " << (r == &shortest ? 2 : 10) << " s: max |e| per run";
    for (double e : r->error) std::cout << " " << e;
    std::cout << " rad; max |tau| per run";
    for (double t : r->torque) std::cout << " " << t;
    std::cout << " N m\n";
  }
  ASSERT_TRUE(longer.theta.allFinite());
  ASSERT_EQ(longer.theta.size(), 2 * 7);
  // "Bounded": the thesis gives no number for 5.3. 0.25 rad (1/8 of the 2 rad motion) is our reading, the
  // same as experiments/5.3 (not derived; a diverging law leaves it by orders of magnitude).
  for (double e : shortest.error) EXPECT_LT(e, 0.25);
  for (double e : longer.error) EXPECT_LT(e, 0.25);
  // The thesis claims that training reduces the error and significantly reduces the torque (task length not
  // given). The torque claim holds for both task lengths.
  EXPECT_LT(shortest.torque[1], shortest.torque[0]);
  EXPECT_LT(longer.torque[1], longer.torque[0]);
  // The error claim holds over 10 s tasks, task after task.
  EXPECT_LT(longer.error[1], longer.error[0]);
  EXPECT_LT(longer.error[2], longer.error[1]);
  // Over 2 s tasks it does not: the error rises with training (measured 0.130, 0.162, 0.175 rad). Asserted,
  // so that a change which makes the 2 s task reproduce the claim is noticed too.
  EXPECT_GT(shortest.error[1], shortest.error[0]);
  EXPECT_GT(shortest.error[2], shortest.error[1]);

  // clear_adaptation returns Theta to 0.
  RobotMrac trained(2);
  trained.restore_adaptive_state(longer.theta);
  ControlInput in;
  in.q = in.qd = Eigen::VectorXd::Zero(2);
  trained.reset(in, false);
  EXPECT_EQ(trained.adaptive_state(), longer.theta);
  trained.reset(in, true);
  EXPECT_EQ(trained.adaptive_state().norm(), 0.0);
}

TEST(RobotMrac, StateRoundTripAndRejection) {
  RobotMrac mrac(2);
  Eigen::VectorXd state = Eigen::VectorXd::LinSpaced(14, -1.0, 1.0);
  mrac.restore_adaptive_state(state);
  EXPECT_EQ(mrac.adaptive_state(), state);
  EXPECT_EQ(mrac.theta()(1, 0), state(1));  // column-major: theta_g first
  EXPECT_THROW(mrac.restore_adaptive_state(Eigen::VectorXd::Zero(13)), std::invalid_argument);
  state(3) = kNaN;
  EXPECT_THROW(mrac.restore_adaptive_state(state), std::invalid_argument);
  EXPECT_EQ(mrac.adaptive_state(), Eigen::VectorXd::LinSpaced(14, -1.0, 1.0));  // unchanged by the rejection
  ControlInput in;
  in.q = in.qd = in.q_desired = in.qd_desired = in.qdd_desired = Eigen::VectorXd::Zero(2);
  in.qd(0) = kNaN;
  EXPECT_THROW(mrac.update(in), std::invalid_argument);
  RobotMracParams p;
  p.alpha = 0.0;
  EXPECT_THROW(RobotMrac(2, p), std::invalid_argument);
}

// Slotine-Li from a 50 % wrong initial estimate. L = 1/2 s^T M s + 1/2 p~^T Gamma^-1 p~ has L' = -s^T K s for
// the continuous law. Discretely, one step changes L by -dt s^T K s plus second-order terms: the Euler update
// adds 1/2 |dp|^2_(Gamma^-1) = 1/2 dt^2 |Y^T s|^2_Gamma, and the held torque adds at most
// 1/2 dt |s| |tau_(k+1) - tau_k| (as in the PD test). The check allows the sum of those per step.
TEST(SlotineLi, ConvergesWithNonIncreasingLyapunovFunction) {
  const Model arm = builtin_robot("thesis2link");
  SlotineLiParams params;
  params.initial_parameters = 0.5 * inertial_parameters(arm);
  SlotineLi sl(arm, params);
  const JointwiseTrajectory traj(CosineProfile(1.0), 2);
  ClosedLoopOptions opt;
  opt.duration = 10.0;
  opt.q0 = Eigen::Vector2d(0.1, -0.1);
  opt.qd0 = Eigen::Vector2d::Zero();
  Data data(arm);
  ReferenceRegressor regressor(arm);
  const Eigen::VectorXd truth = inertial_parameters(arm);
  struct Step {
    double lyapunov, allowance, s_norm;
  };
  std::vector<Step> steps;
  const auto run = run_closed_loop(sl, arm, traj, opt, [&](const Sample& s) {
    const Eigen::VectorXd e = s.q - s.desired.q, ed = s.qd - s.desired.qd;
    const Eigen::VectorXd sv = ed + sl.lambda().cwiseProduct(e);
    const Eigen::VectorXd error = sl.adaptive_state() - truth;
    const double lyapunov =
        0.5 * sv.dot(inertia_matrix(arm, data, s.q) * sv) + 0.5 * error.dot(error.cwiseQuotient(sl.gamma()));
    const Eigen::VectorXd vr = s.desired.qd - sl.lambda().cwiseProduct(e),
                          ar = s.desired.qdd - sl.lambda().cwiseProduct(ed);
    const Eigen::VectorXd yts = regressor.compute(arm, data, s.q, s.qd, vr, ar).transpose() * sv;
    steps.push_back({lyapunov, 0.5 * opt.dt * opt.dt * yts.dot(sl.gamma().cwiseProduct(yts)), sv.norm()});
  });
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
    const double torque_term =
        0.5 * opt.dt * std::max(steps[k].s_norm, steps[k + 1].s_norm) * (run[k + 1].tau - run[k].tau).norm();
    const double allowed = 2.0 * (steps[k + 1].allowance + torque_term) + 1e-12;
    const double rise = steps[k + 1].lyapunov - steps[k].lyapunov;
    worst = std::max(worst, rise - allowed);
    ASSERT_LE(rise, allowed) << "t = " << run[k].t;
  }
  const double early = max_error(run, 0.0), late = max_error(run, 8.0);
  std::cout << "[slotine_li] L: " << steps.front().lyapunov << " -> " << steps.back().lyapunov
            << ", max |e| overall " << early << " rad, after 8 s " << late
            << " rad, worst (rise - allowance) " << worst << "\n";
  EXPECT_LT(steps.back().lyapunov, 0.5 * steps.front().lyapunov);
  EXPECT_LT(late, 0.1 * early);
}

TEST(SlotineLi, ModificationsKeepEstimateNearPriorAndStateRoundTrips) {
  const Model arm = builtin_robot("thesis2link");
  SlotineLiParams params;
  params.sigma = 5.0;
  params.initial_parameters = 0.5 * inertial_parameters(arm);
  SlotineLi leaky(arm, params);
  params.sigma = 0.0;
  SlotineLi plain(arm, params);
  const JointwiseTrajectory traj(CosineProfile(1.0), 2);
  ClosedLoopOptions opt;
  opt.duration = 4.0;
  run_closed_loop(leaky, arm, traj, opt);
  run_closed_loop(plain, arm, traj, opt);
  const Eigen::VectorXd prior = params.initial_parameters;
  EXPECT_LT((leaky.adaptive_state() - prior).norm(), (plain.adaptive_state() - prior).norm());

  const Eigen::VectorXd saved = plain.adaptive_state();
  SlotineLi restored(arm, params);
  restored.restore_adaptive_state(saved);
  EXPECT_EQ(restored.adaptive_state(), saved);
  EXPECT_THROW(restored.restore_adaptive_state(Eigen::VectorXd::Zero(19)), std::invalid_argument);
  Eigen::VectorXd bad = saved;
  bad(0) = kNaN;
  EXPECT_THROW(restored.restore_adaptive_state(bad), std::invalid_argument);
  ControlInput in;
  in.q = in.qd = Eigen::VectorXd::Zero(2);
  restored.reset(in, true);
  EXPECT_EQ(restored.adaptive_state(), prior);
  params.gamma = Eigen::VectorXd::Ones(7);
  EXPECT_THROW(SlotineLi(arm, params), std::invalid_argument);
}

// Section 7.5's setting: Kv = 40, Kp = 400, q_d = 1 - cos(0.5 pi t).
TEST(SelfTuningComputedTorque, TrueParametersTrackLikeComputedTorque) {
  const Model arm = builtin_robot("thesis2link");
  SelfTuningComputedTorque stct(arm);
  ASSERT_TRUE(stct.set_parameters(inertial_parameters(arm).tail(10)));  // the unknown link's entries
  ComputedTorque ct(arm);
  const JointwiseTrajectory traj(CosineProfile(0.5), 2);
  ClosedLoopOptions opt;
  opt.duration = 4.0;
  opt.q0 = Eigen::Vector2d(0.05, -0.05);
  opt.qd0 = Eigen::Vector2d::Zero();
  const auto a = run_closed_loop(stct, arm, traj, opt);
  const auto b = run_closed_loop(ct, arm, traj, opt);
  double diff = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    diff = std::max(diff, (a[k].tau - b[k].tau).cwiseAbs().maxCoeff());
  // Same law, the same numbers through two evaluation paths (regressor vs RNEA): round-off only.
  std::cout << "[self_tuning_ct] true parameters: max |tau - tau_ct| = " << diff << " N m, max |e| after 1 s "
            << max_error(a, 1.0) << " rad\n";
  EXPECT_LT(diff, 1e-8);
  EXPECT_FALSE(stct.last_update_regularized());
}

TEST(SelfTuningComputedTorque, ZeroLink2ParametersCannotHoldLink2) {
  const Model arm = builtin_robot("thesis2link");
  SelfTuningComputedTorque stct(arm);  // link 2 starts at 0 and nobody estimates it
  const JointwiseTrajectory traj(CosineProfile(0.5), 2);
  ClosedLoopOptions opt;
  opt.duration = 2.0;
  const auto run = run_closed_loop(stct, arm, traj, opt);
  const double e2 = [&] {
    double m = 0.0;
    for (const auto& s : run) m = std::max(m, std::abs(s.q(1) - s.desired.q(1)));
    return m;
  }();
  double tau2 = 0.0;
  for (const auto& s : run) tau2 = std::max(tau2, std::abs(s.tau(1)));
  std::cout << "[self_tuning_ct] zero link-2 estimate: max |e2| = " << e2 << " rad, max |tau2| = " << tau2
            << " N m\n";
  // M^_22 = 0 and G^_2 = 0: tau_2 = M^_21 psi_1 = 0 too (link 1's parameters carry no torque to joint 2), so
  // link 2 swings freely under gravity: far off the trajectory.
  EXPECT_LT(tau2, 1e-9);
  EXPECT_GT(e2, 1.0);
}

TEST(SelfTuningComputedTorque, KeepsLastGoodParametersOnBadInput) {
  const Model arm = builtin_robot("thesis2link");
  SelfTuningComputedTorque stct(arm);
  const Eigen::VectorXd truth = inertial_parameters(arm);
  ASSERT_TRUE(stct.set_parameters(truth));
  Eigen::VectorXd nan_vector = truth;
  nan_vector(12) = kNaN;
  EXPECT_FALSE(stct.set_parameters(nan_vector));
  EXPECT_FALSE(stct.set_parameters(Eigen::VectorXd::Ones(7)));
  EXPECT_EQ(stct.rejected_updates(), 2u);
  EXPECT_NE(stct.last_rejection().find("7 entries"), std::string::npos);
  EXPECT_EQ(stct.parameters(), truth);
  // And it still tracks with them (same bound as computed torque with the exact model after 1 s).
  const JointwiseTrajectory traj(CosineProfile(0.5), 2);
  ClosedLoopOptions opt;
  opt.duration = 2.0;
  EXPECT_LT(max_error(run_closed_loop(stct, arm, traj, opt), 1.0), 1e-4);
  EXPECT_THROW(stct.restore_adaptive_state(nan_vector), std::invalid_argument);
  EXPECT_THROW(stct.restore_adaptive_state(Eigen::VectorXd::Ones(3)), std::invalid_argument);
  stct.restore_adaptive_state(2.0 * truth);
  EXPECT_EQ(stct.adaptive_state(), 2.0 * truth);
  ControlInput in;
  in.q = in.qd = Eigen::VectorXd::Zero(2);
  stct.reset(in, true);
  EXPECT_EQ(stct.parameters().tail(10), Eigen::VectorXd::Zero(10));
  EXPECT_EQ(stct.parameters().head(10), truth.head(10));
}

TEST(SelfTuningComputedTorque, IndefiniteEstimateIsRegularized) {
  // Link 2 with the right mass and first moment but a negative rotational inertia about the elbow
  // (T~2zz = -0.2 instead of m2 l2^2 = 1.25): M^_22 < 0, so joint 2's feedback Kv e' + Kp e acts with the
  // wrong sign without regularization.
  const Model arm = builtin_robot("thesis2link");
  Eigen::VectorXd wrong = inertial_parameters(arm).tail(10);
  wrong(9) = -0.2;
  SelfTuningComputedTorqueParams p;
  p.initial_unknown_parameters = wrong;
  p.inertia_floor = 0.1;
  SelfTuningComputedTorque regularized(arm, p);
  p.regularize_inertia = false;
  SelfTuningComputedTorque raw(arm, p);
  const JointwiseTrajectory traj(CosineProfile(0.5), 2);
  ClosedLoopOptions opt;
  opt.duration = 2.0;
  const auto a = run_closed_loop(regularized, arm, traj, opt);
  EXPECT_TRUE(regularized.last_update_regularized());
  double raw_error = std::numeric_limits<double>::infinity();
  try {
    raw_error = max_error(run_closed_loop(raw, arm, traj, opt), 0.0);
  } catch (const std::invalid_argument&) {
    // the plant state became non-finite: the raw law diverged
  }
  const double reg_error = max_error(a, 0.0);
  std::cout << "[self_tuning_ct] T~2zz = -0.2: max |e| regularized (floor 0.1) " << reg_error << " rad, raw "
            << raw_error << " rad\n";
  for (const auto& s : a) ASSERT_TRUE(s.q.allFinite() && s.tau.allFinite());
  EXPECT_LT(reg_error, 0.5 * raw_error);

  SelfTuningComputedTorqueParams badp;
  badp.unknown_links = {2};
  EXPECT_THROW(SelfTuningComputedTorque(arm, badp), std::invalid_argument);
  badp.unknown_links = {};
  badp.initial_unknown_parameters = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(SelfTuningComputedTorque(arm, badp), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm
