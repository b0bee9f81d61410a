// BulletArm's interface contract: clear errors for bad input, state and time bookkeeping, move-only RAII.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/sim/bullet_arm.hpp"
#include "ntvarm/sim/principal_inertia.hpp"

namespace {

using ntvarm::sim::BulletArm;
using Vec2 = Eigen::Vector2d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BulletArmApi, RejectsBadConstruction) {
  const ntvarm::Model model = ntvarm::builtin_robot("thesis2link");
  EXPECT_NE(error_of([&] { BulletArm(model, 0.0); }).find("dt"), std::string::npos);
  EXPECT_NE(error_of([&] { BulletArm(model, -1e-3); }).find("dt"), std::string::npos);
  EXPECT_NE(error_of([&] { BulletArm(model, kNaN); }).find("dt"), std::string::npos);
  ntvarm::Model bad = model;
  bad.links[1].inertia.mass = -1.0;
  EXPECT_NE(error_of([&] { BulletArm(bad, 1e-3); }).find("link2"), std::string::npos);
  ntvarm::Model empty = model;
  empty.links.clear();
  EXPECT_THROW(BulletArm(empty, 1e-3), std::invalid_argument);
}

TEST(BulletArmApi, RejectsBadStateTorqueAndLink) {
  BulletArm sim(ntvarm::builtin_robot("thesis2link"), 1e-3);
  EXPECT_NE(error_of([&] { sim.set_state(Eigen::VectorXd::Zero(3), Vec2::Zero()); }).find("q has size 3"),
            std::string::npos);
  EXPECT_NE(error_of([&] { sim.set_state(Vec2::Zero(), Vec2(0.0, kNaN)); }).find("qd[1]"), std::string::npos);
  EXPECT_NE(error_of([&] { sim.step(Eigen::VectorXd::Zero(1)); }).find("tau has size 1"), std::string::npos);
  sim.set_state(Vec2(0.1, 0.2), Vec2(0.3, 0.4));
  EXPECT_NE(error_of([&] { sim.step(Vec2(kNaN, 0.0)); }).find("tau[0]"), std::string::npos);
  // A rejected step leaves state and time alone.
  EXPECT_EQ(sim.state().q, Vec2(0.1, 0.2));
  EXPECT_EQ(sim.state().qd, Vec2(0.3, 0.4));
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_NE(error_of([&] { sim.set_link_mass(2, 1.0); }).find("link 2 out of range"), std::string::npos);
  EXPECT_NE(error_of([&] { sim.set_link_mass(1, 0.0); }).find("mass"), std::string::npos);
  EXPECT_NE(error_of([&] { sim.set_link_mass(1, kNaN); }).find("mass"), std::string::npos);
  EXPECT_EQ(sim.model().links[1].inertia.mass, 5.0);  // a rejected change leaves the model alone
  EXPECT_THROW(sim.link_placement(5), std::invalid_argument);
  EXPECT_THROW(sim.set_time(kNaN), std::invalid_argument);
}

TEST(BulletArmApi, TimeCountsStepsWithoutDrift) {
  BulletArm sim(ntvarm::builtin_robot("thesis2link"), 1e-3);
  sim.set_time(2.0);
  for (int k = 0; k < 3000; ++k) sim.step(Vec2::Zero());
  EXPECT_DOUBLE_EQ(sim.time(), 5.0);
  sim.set_state(Vec2::Zero(), Vec2::Zero());  // a state reset does not touch the clock
  EXPECT_DOUBLE_EQ(sim.time(), 5.0);
}

TEST(BulletArmApi, ReadStateMatchesStateAndReusesTheVectors) {
  BulletArm sim(ntvarm::builtin_robot("thesis2link"), 1e-3);
  sim.set_state(Vec2(0.3, -0.2), Vec2(0.1, 0.4));
  ntvarm::sim::JointState out;
  sim.read_state(out);  // sizes the empty vectors
  const double* q_buffer = out.q.data();
  const double* qd_buffer = out.qd.data();
  for (int k = 0; k < 10; ++k) {
    sim.step(Vec2(1.0, -1.0));
    sim.read_state(out);
    const ntvarm::sim::JointState fresh = sim.state();
    EXPECT_EQ(out.q, fresh.q);  // the same numbers, bit for bit
    EXPECT_EQ(out.qd, fresh.qd);
  }
  EXPECT_EQ(out.q.data(), q_buffer) << "the plant reads the state every step: no reallocation";
  EXPECT_EQ(out.qd.data(), qd_buffer);
}

TEST(BulletArmApi, MoveOnly) {
  static_assert(!std::is_copy_constructible_v<BulletArm>);
  static_assert(std::is_nothrow_move_constructible_v<BulletArm>);
  BulletArm a(ntvarm::builtin_robot("thesis2link"), 1e-3);
  a.set_state(Vec2(0.5, -0.5), Vec2::Zero());
  BulletArm b = std::move(a);
  b.step(Vec2::Zero());
  EXPECT_TRUE(b.state().q.allFinite());
  EXPECT_THROW(a.state(), std::logic_error);  // NOLINT(bugprone-use-after-move): the contract under test
  BulletArm c(ntvarm::builtin_robot("thesis2link"), 2e-3);
  c = std::move(b);
  EXPECT_EQ(c.dt(), 1e-3);
  EXPECT_NEAR(c.time(), 1e-3, 1e-18);
}

// The inertia Bullet is given is the same inertia: axes * diag(moments) * axes^T reproduces it, axes is a
// rotation.
TEST(PrincipalInertia, ReconstructsTheInertia) {
  const ntvarm::Mat3 r = Eigen::AngleAxisd(0.7, ntvarm::Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const ntvarm::Mat3 inertia = r * ntvarm::Vec3(0.1, 0.25, 0.3).asDiagonal() * r.transpose();
  const ntvarm::sim::PrincipalInertia p = ntvarm::sim::principal_inertia(inertia);
  EXPECT_LT((p.axes * p.moments.asDiagonal() * p.axes.transpose() - inertia).norm(), 1e-15);
  EXPECT_NEAR(p.axes.determinant(), 1.0, 1e-15);
  const ntvarm::sim::PrincipalInertia d = ntvarm::sim::principal_inertia(ntvarm::Vec3(1, 2, 3).asDiagonal());
  EXPECT_EQ(d.axes, ntvarm::Mat3::Identity());
  EXPECT_EQ(d.moments, ntvarm::Vec3(1, 2, 3));
  ntvarm::Mat3 asymmetric = inertia;
  asymmetric(0, 1) += 0.01;
  EXPECT_THROW(ntvarm::sim::principal_inertia(asymmetric), std::invalid_argument);
}
