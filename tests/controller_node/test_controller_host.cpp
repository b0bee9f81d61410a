// ControllerHost in-process: switch timing, blending, fallback to hold, estimate latency, skipped steps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ntvarm/control/self_tuning_computed_torque.hpp"
#include "ntvarm/controller/controller_host.hpp"
#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/integrators.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/trajectory/trajectory.hpp"

namespace ntvarm::controller {
namespace {

constexpr double kDt = 1e-3;

ControllerBuilder node_builder(const Model& model) {
  return [model](const std::string& type, const ControllerParams& params) {
    return make_node_controller(type, model, params, /*allow_test_types=*/true);
  };
}

// The host in closed loop with the analytic two-link arm (RK4, torque held over the step).
class Loop {
 public:
  Loop(ControllerHost& host, const Model& model, const Trajectory& trajectory)
      : host_(host), model_(model), data_(model_), trajectory_(trajectory) {
    const TrajectoryPoint p = trajectory_.at(0.0);
    q_ = p.q;
    qd_ = p.qd;
  }
  HostOutput step() {
    ControlInput in;
    in.time = static_cast<double>(k_) * kDt;
    in.q = q_;
    in.qd = qd_;
    const TrajectoryPoint d = trajectory_.at(in.time);
    in.q_desired = d.q;
    in.qd_desired = d.qd;
    in.qdd_desired = d.qdd;
    HostOutput out = host_.step(k_++, in);
    rk4_step(model_, data_, q_, qd_, out.tau, kDt);
    last_input_ = in;
    return out;
  }
  const ControlInput& last_input() const { return last_input_; }
  const Eigen::VectorXd& q() const { return q_; }

 private:
  ControllerHost& host_;
  Model model_;
  Data data_;
  const Trajectory& trajectory_;
  Eigen::VectorXd q_, qd_;
  std::uint64_t k_ = 0;
  ControlInput last_input_;
};

ControlInput at_rest(const Eigen::VectorXd& q, double time) {
  ControlInput in;
  in.time = time;
  in.q = q;
  in.qd = Eigen::VectorXd::Zero(q.size());
  in.q_desired = q;
  in.qd_desired = in.qd;
  in.qdd_desired = in.qd;
  return in;
}

TEST(ControllerHost, SwitchTakesEffectAtTheRequestedStepExactly) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {{"pd", "pd_gravity", {}}, {"ct", "computed_torque", {}}};
  config.active = "pd";
  ControllerHost host(config, node_builder(model), model.dof());
  const JointwiseTrajectory trajectory(SineProfile(0.5, 1.0, 1.0), 2);
  Loop loop(host, model, trajectory);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(loop.step().controller, "pd");
  ASSERT_TRUE(host.request_switch("ct", 100, 0, 7));
  EXPECT_EQ(host.status().pending_switch_step, 100u);
  for (std::uint64_t k = 10; k < 200; ++k) {
    const HostOutput out = loop.step();
    EXPECT_EQ(out.controller, k < 100 ? "pd" : "ct") << "step " << k;
    EXPECT_EQ(out.switched, k == 100) << "step " << k;
    if (k == 99) {
      EXPECT_TRUE(host.take_outcomes().empty());  // not resolved before it takes effect
    }
    if (k == 100) {
      const auto outcomes = host.take_outcomes();
      ASSERT_EQ(outcomes.size(), 1u);
      EXPECT_EQ(outcomes[0].request_id, 7u);
      EXPECT_TRUE(outcomes[0].accepted);
    }
  }
  // A step already passed, or 0, means the next step.
  ASSERT_TRUE(host.request_switch("pd", 50, 0, 8));
  EXPECT_EQ(loop.step().controller, "pd");  // step 200
  ASSERT_TRUE(host.request_switch("ct", 0, 0, 9));
  EXPECT_EQ(loop.step().controller, "ct");  // step 201
  const HostStatus s = host.status();
  EXPECT_EQ(s.active, "ct");
  EXPECT_EQ(s.previous, "pd");
  EXPECT_EQ(s.switch_count, 3u);
  EXPECT_FALSE(s.fallback_active);
  // An unknown name is refused at once and changes nothing.
  EXPECT_FALSE(host.request_switch("nope", 0));
  host.take_outcomes();
  EXPECT_EQ(loop.step().controller, "ct");
}

TEST(ControllerHost, SupersededRequestIsResolvedAsRefused) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {{"pd", "pd_gravity", {}}, {"ct", "computed_torque", {}}};
  config.active = "pd";
  ControllerHost host(config, node_builder(model), model.dof());
  host.request_switch("ct", 10, 0, 1);
  host.request_switch("pd", 20, 0, 2);
  const auto outcomes = host.take_outcomes();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].request_id, 1u);
  EXPECT_FALSE(outcomes[0].accepted);
}

// At rest both laws give constant torques a and b, so with blend N every step of the blend moves the
// torque by exactly (b - a)/(N + 1): the jump |b - a| of an unblended switch, divided into N + 1 equal
// steps (up to rounding, 1e-12 of the torque).
TEST(ControllerHost, BlendSplitsTheTorqueJumpIntoEqualSteps) {
  const Model model = thesis_two_link();
  HostConfig config;
  // A 40 % error in the model's inertial parameters: a different gravity torque at the same state.
  config.controllers = {{"a", "pd_gravity", {}}, {"b", "pd_gravity", {{"parameter_scale", {0.6}}}}};
  config.active = "a";
  const Eigen::Vector2d q(0.3, 0.4);
  for (std::uint32_t blend : {0u, 9u, 99u}) {
    ControllerHost host(config, node_builder(model), model.dof());
    Eigen::VectorXd previous;
    double largest_step = 0.0;
    Eigen::VectorXd a, b;
    for (std::uint64_t k = 0; k < 200; ++k) {
      if (k == 20) host.request_switch("b", 50, blend);
      const HostOutput out = host.step(k, at_rest(q, static_cast<double>(k) * kDt));
      if (k == 49) a = out.tau;
      if (k == 199) b = out.tau;
      EXPECT_EQ((out.flags & kBlending) != 0, k >= 50 && k < 50 + blend) << "step " << k;
      if (previous.size()) largest_step = std::max(largest_step, (out.tau - previous).cwiseAbs().maxCoeff());
      previous = out.tau;
    }
    const double jump = (b - a).cwiseAbs().maxCoeff();
    ASSERT_GT(jump, 10.0);  // N m: the test means something only if the laws differ
    EXPECT_NEAR(largest_step, jump / (blend + 1), 1e-12 * (1.0 + jump)) << "blend " << blend;
  }
}

// In motion: replaying the measured states into separate instances of the two laws gives their torques
// a_k and b_k; during the blend the host must apply exactly (1 - w_k) a_k + w_k b_k, w_k = j/(N + 1)
// (rounding: 1e-12 of the torque), and the largest torque step stays far below the unblended jump.
TEST(ControllerHost, BlendIsTheWeightedSumOfBothLawsInMotion) {
  const Model model = thesis_two_link();
  HostConfig config;
  const ControllerParams mismatched{{"parameter_scale", {0.6}}};
  config.controllers = {{"pd", "pd_gravity", {}}, {"ct", "computed_torque", mismatched}};
  config.active = "pd";
  config.shadow = {"ct"};  // warm at the switch: not reset, so the replayed instance matches it
  const JointwiseTrajectory trajectory(CosineProfile(2.0, 0.5, 0.5), 2);  // 0.5 + 0.5 (1 - cos 2 pi t)
  const std::uint32_t blend = 100;
  const std::uint64_t switch_step = 500;
  ControllerHost host(config, node_builder(model), model.dof());
  auto pd = make_node_controller("pd_gravity", model, {}, false);
  auto ct = make_node_controller("computed_torque", model, mismatched, false);
  Loop loop(host, model, trajectory);
  Eigen::VectorXd previous;
  double largest_step_in_blend = 0.0, jump = 0.0;
  for (std::uint64_t k = 0; k < 800; ++k) {
    if (k == 400) host.request_switch("ct", switch_step, blend);
    const HostOutput out = loop.step();
    ControlInput in = loop.last_input();
    if (k == 0) {
      pd->reset(in, false);
      ct->reset(in, false);
    }
    in.dt = k == 0 ? 0.0 : kDt;
    const Eigen::VectorXd a = pd->update(in), b = ct->update(in);
    Eigen::VectorXd expected = k < switch_step ? a : b;
    if (k >= switch_step && k < switch_step + blend) {
      const double w = static_cast<double>(k - switch_step + 1) / (blend + 1);
      expected = (1.0 - w) * a + w * b;
    }
    ASSERT_TRUE(out.tau.isApprox(expected, 1e-12))
        << "step " << k << ": " << out.tau.transpose() << " vs " << expected.transpose();
    if (k == switch_step) jump = (b - a).cwiseAbs().maxCoeff();
    if (k >= switch_step && k <= switch_step + blend) {
      largest_step_in_blend = std::max(largest_step_in_blend, (out.tau - previous).cwiseAbs().maxCoeff());
    }
    previous = out.tau;
  }
  ASSERT_GT(jump, 10.0);
  EXPECT_LT(largest_step_in_blend, jump / 5.0);
}

// The node sends the command first and runs the shadows after it (command() then run_shadows()). An
// adaptive shadow must stay warm that way: its torques equal those of an instance updated every step with
// dt = kDt (a shadow re-seeded each step would restart its adaptation at dt = 0 and differ within steps).
TEST(ControllerHost, ShadowsRunAfterTheCommandStayWarm) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {{"pd", "pd_gravity", {}}, {"adaptive", "performance_adaptive", {}}};
  config.active = "pd";
  config.shadow = {"adaptive"};
  const JointwiseTrajectory trajectory(CosineProfile(2.0, 0.5, 0.5), 2);
  ControllerHost host(config, node_builder(model), model.dof());
  auto pd = make_node_controller("pd_gravity", model, {}, false);
  auto adaptive = make_node_controller("performance_adaptive", model, {}, false);
  Data data(model);
  TrajectoryPoint p = trajectory.at(0.0);
  Eigen::VectorXd q = p.q, qd = p.qd;
  double shadow_moved = 0.0;
  for (std::uint64_t k = 0; k < 300; ++k) {
    ControlInput in;
    in.time = static_cast<double>(k) * kDt;
    in.q = q;
    in.qd = qd;
    p = trajectory.at(in.time);
    in.q_desired = p.q;
    in.qd_desired = p.qd;
    in.qdd_desired = p.qdd;
    const HostOutput out = host.command(k, in);
    EXPECT_TRUE(out.shadows.empty());
    const std::vector<ShadowOutput> shadows = host.run_shadows(k, in);
    if (k == 0) {
      pd->reset(in, false);
      adaptive->reset(in, false);
    }
    ControlInput replay = in;
    replay.dt = k == 0 ? 0.0 : kDt;
    const Eigen::VectorXd a = pd->update(replay), b = adaptive->update(replay);
    ASSERT_TRUE(out.tau.isApprox(a, 1e-12)) << "step " << k;
    ASSERT_EQ(shadows.size(), 1u);
    EXPECT_EQ(shadows[0].name, "adaptive");
    ASSERT_TRUE(shadows[0].tau.isApprox(b, 1e-12))
        << "step " << k << ": " << shadows[0].tau.transpose() << " vs " << b.transpose();
    shadow_moved = std::max(shadow_moved, (b - a).cwiseAbs().maxCoeff());
    rk4_step(model, data, q, qd, out.tau, kDt);
  }
  EXPECT_GT(shadow_moved, 1e-3);  // the two laws differ, so the comparison above can tell them apart
  // Shadows only for the step just computed, and once.
  EXPECT_THROW(host.run_shadows(299, at_rest(q, 0.299)), std::invalid_argument);
  host.command(300, at_rest(q, 0.300));
  EXPECT_THROW(host.run_shadows(299, at_rest(q, 0.299)), std::invalid_argument);
  EXPECT_EQ(host.run_shadows(300, at_rest(q, 0.300)).size(), 1u);
  EXPECT_THROW(host.run_shadows(300, at_rest(q, 0.300)), std::invalid_argument);
}

TEST(ControllerHost, NonFiniteTorqueFallsBackToHold) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {{"bad", "nan_after", {{"after", {30}}}}, {"pd", "pd_gravity", {}}};
  config.active = "bad";
  ControllerHost host(config, node_builder(model), model.dof());
  const JointwiseTrajectory trajectory(SineProfile(0.5, 1.0, 1.0), 2);
  Loop loop(host, model, trajectory);
  Eigen::VectorXd q_at_failure;
  for (std::uint64_t k = 0; k < 3500; ++k) {
    if (k == 30) q_at_failure = loop.q();
    const HostOutput out = loop.step();
    ASSERT_TRUE(out.tau.allFinite()) << "step " << k;
    EXPECT_EQ(out.controller, k < 30 ? "bad" : "hold") << "step " << k;
    EXPECT_EQ((out.flags & kFallback) != 0, k >= 30) << "step " << k;
  }
  const HostStatus s = host.status();
  EXPECT_TRUE(s.fallback_active);
  EXPECT_EQ(s.active, "hold");
  EXPECT_EQ(s.previous, "bad");
  ASSERT_TRUE(s.last_event);
  EXPECT_EQ(s.last_event->step, 30u);
  EXPECT_NE(s.last_event->text.find("non-finite"), std::string::npos) << s.last_event->text;
  // The hold law (PD 400/40 + exact gravity) brings the arm back to where it failed. Caught at about
  // pi rad/s with a shoulder inertia of about 12 kg m^2: omega_n = sqrt(400/12) = 5.8 rad/s, damping
  // 40/(2 sqrt(400 12)) = 0.29, so the swing (about v/omega_n = 0.55 rad) decays as exp(-1.7 t): after
  // 3.47 s below 0.55 exp(-5.9) = 2e-3 rad; 0.02 leaves room for the coupling the estimate ignores.
  EXPECT_LT((loop.q() - q_at_failure).cwiseAbs().maxCoeff(), 0.02);
  // A switch out of the fallback works.
  host.request_switch("pd", 0, 0, 3);
  EXPECT_EQ(loop.step().controller, "pd");
  EXPECT_FALSE(host.status().fallback_active);
}

// A law that throws as soon as it is reset (a failed activation).
class ThrowsOnReset final : public Controller {
 public:
  std::string type() const override { return "throws_on_reset"; }
  void reset(const ControlInput&, bool) override { throw std::runtime_error("cannot activate"); }
  Eigen::VectorXd update(const ControlInput& in) override { return Eigen::VectorXd::Zero(in.q.size()); }
};

TEST(ControllerHost, FailedSwitchFallsBackToHoldAndIsRefused) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {
      {"pd", "pd_gravity", {}}, {"broken", "throws_on_reset", {}}, {"nan", "nan_after", {}}};
  config.active = "pd";
  const ControllerBuilder base = node_builder(model);
  ControllerHost host(
      config,
      [&](const std::string& type, const ControllerParams& p) -> std::unique_ptr<Controller> {
        if (type == "throws_on_reset") return std::make_unique<ThrowsOnReset>();
        return base(type, p);
      },
      model.dof());
  const Eigen::Vector2d q(0.1, 0.2);
  host.step(0, at_rest(q, 0.0));
  host.request_switch("broken", 0, 10, 5);
  HostOutput out = host.step(1, at_rest(q, kDt));
  EXPECT_EQ(out.controller, "hold");
  EXPECT_TRUE(out.flags & kFallback);
  EXPECT_FALSE(out.flags & kBlending);  // no blending into a law that never ran
  auto outcomes = host.take_outcomes();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].accepted);
  EXPECT_NE(outcomes[0].detail.find("cannot activate"), std::string::npos);
  // A law that returns NaN at its first update: refused, hold again.
  host.request_switch("pd", 0, 0, 6);
  host.step(2, at_rest(q, 2 * kDt));
  host.request_switch("nan", 0, 20, 7);
  out = host.step(3, at_rest(q, 3 * kDt));
  EXPECT_EQ(out.controller, "hold");
  EXPECT_TRUE(out.tau.allFinite());
  outcomes = host.take_outcomes();
  ASSERT_EQ(outcomes.size(), 2u);
  EXPECT_TRUE(outcomes[0].accepted);
  EXPECT_FALSE(outcomes[1].accepted);
}

TEST(ControllerHost, EstimateIsAppliedAtStampPlusLatencyExactly) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {{"stc", "self_tuning_computed_torque", {}}};
  config.active = "stc";
  config.estimate_latency_steps = 5;
  ControllerHost host(config, node_builder(model), model.dof());
  const auto& stc = dynamic_cast<const SelfTuningComputedTorque&>(*host.find("stc"));
  const Eigen::VectorXd initial = stc.parameters();
  Eigen::VectorXd estimate = inertial_parameters(model);
  const Eigen::Vector2d q(0.1, 0.2);
  for (std::uint64_t k = 0; k < 40; ++k) {
    if (k == 12) {
      ASSERT_TRUE(host.offer_estimate(20, estimate));  // arrives early, used from step 25
    }
    host.step(k, at_rest(q, static_cast<double>(k) * kDt));
    if (k < 25) {
      EXPECT_EQ(stc.parameters(), initial) << "step " << k;
    } else {
      EXPECT_EQ(stc.parameters(), estimate) << "step " << k;
    }
  }
  EXPECT_EQ(host.status().estimates.applied_stamp, 20u);
  // Bad ones are ignored and counted: not finite, wrong size, out of order.
  Eigen::VectorXd nan = estimate;
  nan(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(host.offer_estimate(30, nan));
  EXPECT_FALSE(host.offer_estimate(31, Eigen::VectorXd::Ones(7)));
  EXPECT_FALSE(host.offer_estimate(20, estimate));  // the stamp already accepted
  // Late (its step 32 + 5 is already computed... here 39 >= 37): applied at the next step.
  Eigen::VectorXd newer = estimate * 1.1;
  EXPECT_TRUE(host.offer_estimate(32, newer));
  host.step(40, at_rest(q, 40 * kDt));
  EXPECT_EQ(stc.parameters(), newer);
  const EstimateCounters c = host.status().estimates;
  EXPECT_EQ(c.offered, 5u);
  EXPECT_EQ(c.rejected, 3u);
  EXPECT_EQ(c.late, 1u);
  EXPECT_EQ(c.applied, 2u);
}

// A refused estimate with a far-future stamp (a NaN bit pattern read as a step) must not be remembered as the
// newest stamp: every later, legitimate estimate would then count as out of order and be ignored.
TEST(ControllerHost, RefusedEstimateDoesNotShutOutLaterOnes) {
  const Model model = thesis_two_link();
  HostConfig config;
  config.controllers = {{"stc", "self_tuning_computed_torque", {}}};
  config.active = "stc";
  config.estimate_latency_steps = 1;
  ControllerHost host(config, node_builder(model), model.dof());
  const auto& stc = dynamic_cast<const SelfTuningComputedTorque&>(*host.find("stc"));
  Eigen::VectorXd estimate = inertial_parameters(model);
  Eigen::VectorXd nan = estimate;
  nan(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(host.offer_estimate(9221120237041090560ULL, nan));
  EXPECT_FALSE(host.offer_estimate(9221120237041090561ULL, Eigen::VectorXd::Ones(3)));
  EXPECT_FALSE(host.status().estimates.newest_stamp.has_value());
  const Eigen::Vector2d q(0.1, 0.2);
  ASSERT_TRUE(host.offer_estimate(10, estimate));
  for (std::uint64_t k = 0; k <= 11; ++k) host.step(k, at_rest(q, static_cast<double>(k) * kDt));
  EXPECT_EQ(stc.parameters(), estimate);
  EXPECT_EQ(host.status().estimates.applied_stamp, 10u);
}

TEST(ControllerHost, SkippedStepSendsTheHoldTorqueAndKeepsTheActiveLaw) {
  const Model model = thesis_two_link();
  Data data(model);
  HostConfig config;
  config.controllers = {{"pd", "pd_gravity", {}}};
  config.active = "pd";
  ControllerHost host(config, node_builder(model), model.dof());
  EXPECT_EQ(host.skip_step(0).tau, Eigen::VectorXd::Zero(2));  // no good state yet
  const Eigen::Vector2d q(0.3, -0.2);
  host.step(1, at_rest(q, kDt));
  ControlInput bad = at_rest(q, 2 * kDt);
  bad.q(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(host.valid_state(bad));
  EXPECT_THROW(host.step(2, bad), std::invalid_argument);
  const HostOutput out = host.skip_step(2);
  EXPECT_EQ(out.controller, "hold");
  EXPECT_EQ(out.flags, kFallback | kStale);
  // At the last good state at rest the hold law gives exactly G(q).
  EXPECT_TRUE(out.tau.isApprox(gravity_torque(model, data, q), 1e-12));
  EXPECT_EQ(host.step(3, at_rest(q, 3 * kDt)).controller, "pd");
  EXPECT_FALSE(host.status().fallback_active);
  EXPECT_EQ(host.status().skipped_steps, 2u);
  EXPECT_THROW(host.step(3, at_rest(q, 3 * kDt)), std::invalid_argument);  // steps must increase
}

TEST(ControllerHost, RejectsBadConfigurations) {
  const Model model = thesis_two_link();
  const ControllerBuilder b = node_builder(model);
  auto make = [&](HostConfig c) { ControllerHost host(std::move(c), b, model.dof()); };
  HostConfig ok;
  ok.controllers = {{"pd", "pd_gravity", {}}};
  ok.active = "pd";
  EXPECT_NO_THROW(make(ok));
  HostConfig c = ok;
  c.active = "ct";
  EXPECT_THROW(make(c), std::invalid_argument);
  c = ok;
  c.controllers.push_back({"pd", "computed_torque", {}});
  EXPECT_THROW(make(c), std::invalid_argument);
  c = ok;
  c.controllers.push_back({"hold", "pd_gravity", {}});
  EXPECT_THROW(make(c), std::invalid_argument);
  c = ok;
  c.controllers.push_back({std::string(32, 'x'), "pd_gravity", {}});
  EXPECT_THROW(make(c), std::invalid_argument);
  c = ok;
  c.shadow = {"ghost"};
  EXPECT_THROW(make(c), std::invalid_argument);
  c = ok;
  c.controllers[0].params["kp"] = {1.0, 2.0, 3.0};
  EXPECT_THROW(make(c), std::invalid_argument);
  // Test-only types need the flag.
  EXPECT_THROW(make_node_controller("nan_after", model, {}, false), std::invalid_argument);
  EXPECT_THROW(make_node_controller("performance_adaptive", model, {{"integration", "euler"}}, false),
               std::invalid_argument);
  EXPECT_THROW(make_node_controller("performance_adaptive", model, {{"kk", {3}}}, false),
               std::invalid_argument);
  EXPECT_EQ(
      make_node_controller("performance_adaptive", model, {{"k", {30}}, {"alpha_m", {0.1, 100, 0.1}}}, false)
          ->type(),
      "performance_adaptive");
}

}  // namespace
}  // namespace ntvarm::controller
