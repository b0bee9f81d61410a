// The Bullet plant of the thesis's two-link arm against the closed form of Appendix A, written out here
// independently of both Bullet and the core library's algorithms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/sim/bullet_arm.hpp"

namespace {

using ntvarm::sim::BulletArm;
using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

// Appendix A: point masses m1, m2 at the tips of links of length l1, l2; q1 absolute, q2 relative.
struct AppendixA {
  double l1 = 0.7, l2 = 0.5, m1 = 10.0, m2 = 5.0, g = 9.8;

  Mat2 inertia(const Vec2& q) const {
    const double c2 = std::cos(q[1]);
    Mat2 m;
    m(0, 0) = (2.0 * l1 * c2 + l2) * l2 * m2 + l1 * l1 * (m1 + m2);
    m(0, 1) = m(1, 0) = l2 * l2 * m2 + l1 * l2 * c2 * m2;
    m(1, 1) = l2 * l2 * m2;
    return m;
  }
  Vec2 gravity(const Vec2& q) const {
    const double c12 = std::cos(q[0] + q[1]);
    return {g * (m2 * l2 * c12 + (m1 + m2) * l1 * std::cos(q[0])), m2 * l2 * g * c12};
  }
  // V(qd, q) qd + G(q)
  Vec2 bias(const Vec2& q, const Vec2& qd) const {
    const double h = l1 * l2 * m2 * std::sin(q[1]);
    return Vec2(-2.0 * h * qd[1] * qd[0] - h * qd[1] * qd[1], h * qd[0] * qd[0]) + gravity(q);
  }
  Vec2 acceleration(const Vec2& q, const Vec2& qd, const Vec2& tau) const {
    return inertia(q).ldlt().solve(tau - bias(q, qd));
  }
  Vec2 tip(const Vec2& q) const {
    return {l1 * std::cos(q[0]) + l2 * std::cos(q[0] + q[1]),
            l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1])};
  }
};

// Gravity compensation from the arm's own state plus a smooth multi-sine that is zero at t = 0. Compensating
// gravity from the own state makes the error dynamics neutral (no gravity stiffness, so round-off is not
// amplified exponentially as it is for an inverted pendulum: with gravity compensated from another state the
// sensitivity grows like e^(2.4 t), ~1e5 over 5 s); starting from rest with zero torque residual gives q''(0)
// = 0, which removes semi-implicit Euler's initial half-step velocity offset (see test 2).
Vec2 torque_profile(const AppendixA& arm, double t, const Vec2& q, double amplitude) {
  const double two_pi = 2.0 * std::numbers::pi;
  const Vec2 wiggle(std::sin(two_pi * 0.5 * t) + 0.5 * std::sin(two_pi * 1.3 * t),
                    0.4 * std::sin(two_pi * 0.8 * t) + 0.2 * std::sin(two_pi * 2.1 * t));
  return arm.gravity(q) + amplitude * wiggle;
}

Vec2 q_of(const BulletArm& sim) { return sim.state().q; }

}  // namespace

// 1. Bullet's step is semi-implicit Euler of the same dynamics. Both integrate from the same state under the
// same torque law, so the only difference is round-off: each step computes q'' to a relative error of a few
// eps (eps = 2.2e-16; the 2x2 solve and the trigonometry), an absolute ~10 eps |q''| <= 6e-14 rad/s^2 for
// this vigorous profile (|q''| <= 27 rad/s^2, |qd| <= 6 rad/s). The error dynamics are neutral (see
// torque_profile), so the differences add up at most like T^2 * 6e-14 ~ 1.5e-12 rad over T = 5 s, far below
// the required 1e-9 rad.
TEST(BulletArmTwoLink, EqualsSemiImplicitEulerOfAppendixA) {
  const AppendixA arm;
  const double dt = 1e-3;
  BulletArm sim(ntvarm::builtin_robot("thesis2link"), dt);
  Vec2 q(0.3, -0.5), qd(0.0, 0.0);
  sim.set_state(q, qd);

  double max_error = 0.0;
  const int steps = 5000;
  for (int k = 0; k < steps; ++k) {
    qd += dt * arm.acceleration(q, qd, torque_profile(arm, k * dt, q, 20.0));
    q += dt * qd;
    sim.step(torque_profile(arm, k * dt, q_of(sim), 20.0));
    max_error = std::max(max_error, (q_of(sim) - q).cwiseAbs().maxCoeff());
  }
  std::printf("two-link, Bullet vs semi-implicit Euler (Appendix A), 5 s at 1 ms: max |dq| = %.3g rad\n",
              max_error);
  EXPECT_LT(max_error, 1e-9);
  EXPECT_NEAR(sim.time(), 5.0, 1e-12);
}

// 2. Against the continuous-time solution (RK4 at the same dt; its error O(dt^4) ~ 1e-12 is negligible).
// Semi-implicit Euler is leapfrog whose velocity is read half a step late: for q'' = a(q, t) its positions
// are second-order accurate, and the first-order position error has two sources:
//  - the initial velocity: leapfrog's first velocity should be qd(dt/2) = qd0 + (dt/2) q''(0) but is
//    qd0 + dt q''(0), a drift of (dt/2) q''(0) t. The profile has q''(0) = 0, so this term is absent (with
//    the multi-sine phases of an earlier draft, q''(0) ~ 1 rad/s^2, it alone gave ~2.5e-3 rad at 5 s);
//  - the velocity argument of a (Coriolis terms) lags by dt/2: da = -(dt/2) (da/dqd) q'', with
//    |da/dqd| <= 2 l1 l2 m2 |qd| |M^-1| ~ 5 s^-1 and |q''| <= 3 rad/s^2 for this gentle profile (|qd| <= 0.6
//    rad/s). da ~ 7e-3 rad/s^2 oscillates with the multi-sine (periods 0.5-2 s, omega ~ 3-13 rad/s), so its
//    double integral stays near da / omega^2 per cycle and accumulates slowly: ~1e-5-1e-4 rad over 5 s.
// Asserted: the required 1e-4 rad at 1 ms, and first order: halving dt halves the error (ratio 2 within 15 %,
// allowing the O(dt) relative remainder and taking the ratio of maxima over time).
namespace {

double max_error_against_rk4(double dt, double amplitude) {
  const AppendixA arm;
  BulletArm sim(ntvarm::builtin_robot("thesis2link"), dt);
  const Vec2 q0(0.3, -0.5), qd0(0.0, 0.0);
  sim.set_state(q0, qd0);
  Vec2 q = q0, qd = qd0;
  auto derivative = [&](double t, const Vec2& qs, const Vec2& qds, Vec2& dq, Vec2& dqd) {
    dq = qds;
    dqd = arm.acceleration(qs, qds, torque_profile(arm, t, qs, amplitude));
  };
  double max_error = 0.0;
  const int steps = static_cast<int>(std::lround(5.0 / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    sim.step(torque_profile(arm, t, q_of(sim), amplitude));
    Vec2 k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;
    derivative(t, q, qd, k1q, k1v);
    derivative(t + dt / 2, q + dt / 2 * k1q, qd + dt / 2 * k1v, k2q, k2v);
    derivative(t + dt / 2, q + dt / 2 * k2q, qd + dt / 2 * k2v, k3q, k3v);
    derivative(t + dt, q + dt * k3q, qd + dt * k3v, k4q, k4v);
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    max_error = std::max(max_error, (q_of(sim) - q).cwiseAbs().maxCoeff());
  }
  return max_error;
}

}  // namespace

TEST(BulletArmTwoLink, FirstOrderCloseToRk4OnGentleTrajectory) {
  const double error_1ms = max_error_against_rk4(1e-3, 2.0);
  const double error_05ms = max_error_against_rk4(0.5e-3, 2.0);
  std::printf("two-link, Bullet vs RK4, 5 s: max |dq| = %.3g rad at 1 ms, %.3g rad at 0.5 ms (ratio %.3f)\n",
              error_1ms, error_05ms, error_1ms / error_05ms);
  EXPECT_LT(error_1ms, 1e-4);
  EXPECT_NEAR(error_1ms / error_05ms, 2.0, 0.3);
}

// 4. Payload change: after set_link_mass the one-step acceleration (qd1 - qd0) / dt is the closed form with
// the new mass. Round-off: qd ~ 1 rad/s carries an absolute error ~ 2 eps, divided by dt = 1e-3 that is
// ~5e-13 rad/s^2; the closed form itself is good to ~10 eps * |q''|. 1e-9 rad/s^2 leaves three orders of
// margin while a wrong mass (5 kg instead of 10) changes q'' by O(1).
TEST(BulletArmTwoLink, PayloadChangeMatchesAnalyticModel) {
  const double dt = 1e-3;
  BulletArm sim(ntvarm::builtin_robot("thesis2link"), dt);
  const Vec2 q(0.4, 0.9), qd(0.7, -1.1), tau(30.0, -4.0);
  sim.set_state(q, qd);
  sim.step(tau);  // some history before the change; the change must keep the state
  const ntvarm::sim::JointState before = sim.state();
  sim.set_link_mass(1, 10.0);
  const ntvarm::sim::JointState after = sim.state();
  EXPECT_EQ((after.q - before.q).norm(), 0.0);
  EXPECT_EQ((after.qd - before.qd).norm(), 0.0);
  EXPECT_EQ(sim.model().links[1].inertia.mass, 10.0);

  AppendixA heavy;
  heavy.m2 = 10.0;
  sim.step(tau);
  const Vec2 qdd_bullet = (sim.state().qd - after.qd) / dt;
  const Vec2 qdd_heavy = heavy.acceleration(after.q, after.qd, tau);
  const Vec2 qdd_light = AppendixA{}.acceleration(after.q, after.qd, tau);
  std::printf("two-link payload 5 -> 10 kg: |qdd_bullet - qdd_model| = %.3g (light model differs by %.3g)\n",
              (qdd_bullet - qdd_heavy).cwiseAbs().maxCoeff(), (qdd_light - qdd_heavy).cwiseAbs().maxCoeff());
  EXPECT_LT((qdd_bullet - qdd_heavy).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((qdd_light - qdd_heavy).cwiseAbs().maxCoeff(), 0.1);  // the check can tell the two masses apart
}

// 5. Joint convention: Bullet's q is the model's (q1 absolute from +x, q2 relative, counter-clockwise about
// +z). The tip from Bullet's kinematics equals the closed form and the core's forward kinematics to round-off
// of the quaternion conversions (~1e-15 m); 1e-12 m.
TEST(BulletArmTwoLink, JointConventionMatchesForwardKinematics) {
  const ntvarm::Model model = ntvarm::builtin_robot("thesis2link");
  ntvarm::Data data(model);
  const AppendixA arm;
  BulletArm sim(model, 1e-3);
  const double half_pi = std::numbers::pi / 2;
  const Vec2 configurations[] = {{0.0, 0.0}, {half_pi, 0.0}, {0.0, half_pi}, {half_pi, half_pi}, {-0.8, 2.5}};
  for (const Vec2& q : configurations) {
    sim.set_state(q, Vec2::Zero());
    const ntvarm::Vec3 tip = sim.tool_position();
    ntvarm::forward_kinematics(model, data, q);
    const ntvarm::Vec3 tip_core = data.base_to_link[1].act_point(model.tool.translation);
    const Vec2 tip_closed = arm.tip(q);
    EXPECT_NEAR(tip.x(), tip_closed.x(), 1e-12) << "q = " << q.transpose();
    EXPECT_NEAR(tip.y(), tip_closed.y(), 1e-12) << "q = " << q.transpose();
    EXPECT_NEAR(tip.z(), 0.0, 1e-12);
    EXPECT_LT((tip - tip_core).norm(), 1e-12) << "q = " << q.transpose();
  }
  sim.set_state(Vec2::Zero(), Vec2::Zero());
  EXPECT_LT((sim.tool_position() - ntvarm::Vec3(1.2, 0.0, 0.0)).norm(), 1e-12);
  sim.set_state(Vec2(half_pi, 0.0), Vec2::Zero());
  EXPECT_LT((sim.tool_position() - ntvarm::Vec3(0.0, 1.2, 0.0)).norm(), 1e-12);
}
