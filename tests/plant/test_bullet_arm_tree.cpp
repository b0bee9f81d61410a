// The Bullet plant builds the model's tree (btMultiBody with a parent index per link): on the seven-joint
// arm with a two-finger gripper (robots/test/gripper_arm.urdf), Bullet's forward dynamics undoes the core's
// inverse dynamics, and its link frames are the core's forward kinematics.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <limits>
#include <random>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/sim/bullet_arm.hpp"

namespace {

using Eigen::VectorXd;
using ntvarm::Model;
using ntvarm::sim::BulletArm;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Model gripper_arm() { return ntvarm::load_robot(std::string(NTVARM_TEST_ROBOTS_DIR) + "/gripper_arm.urdf"); }

VectorXd random_vector(std::mt19937& rng, Eigen::Index n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

TEST(BulletArmTree, BulletForwardDynamicsUndoesTheTreeInverseDynamics) {
  const Model model = gripper_arm();
  ASSERT_FALSE(model.is_chain());
  ntvarm::Data data(model);
  BulletArm sim(model, 1e-3);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(31);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const VectorXd q = random_vector(rng, n, 2.0), qd = random_vector(rng, n, 1.5),
                   qdd = random_vector(rng, n, 4.0);
    const VectorXd tau = ntvarm::rnea(model, data, q, qd, qdd);
    // One semi-implicit Euler step: the velocity change is dt * q''(q, qd, tau) (shared/NOTES.md).
    sim.set_state(q, qd);
    sim.step(tau);
    const VectorXd qdd_bullet = (sim.state().qd - qd) / sim.dt();
    // Round-off: Bullet's ABA gives q'' to about cond(M) eps (|q''| + |tau| / lambda_min(M)) (100 covers
    // the operations per entry); reading q'' back as a velocity difference adds eps |qd| / dt.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ntvarm::inertia_matrix(model, data, q));
    const double lambda_min = eig.eigenvalues().minCoeff();
    const double condition = eig.eigenvalues().maxCoeff() / lambda_min;
    const double tolerance =
        100.0 * condition * kEps * (qdd.cwiseAbs().maxCoeff() + tau.cwiseAbs().maxCoeff() / lambda_min) +
        10.0 * kEps * (qd.cwiseAbs().maxCoeff() + 1.0) / sim.dt();
    const double error = (qdd_bullet - qdd).cwiseAbs().maxCoeff();
    worst = std::max(worst, error / tolerance);
    ASSERT_LT(error, tolerance) << "trial " << trial << "\nbullet " << qdd_bullet.transpose() << "\ncore   "
                                << qdd.transpose();
  }
  std::printf(
      "gripper_arm: Bullet q'' vs the commanded q'' of the core's RNEA, worst error / tolerance = %.3g\n",
      worst);
}

TEST(BulletArmTree, LinkFramesAreTheTreeForwardKinematics) {
  const Model model = gripper_arm();
  ntvarm::Data data(model);
  BulletArm sim(model, 1e-3);
  std::mt19937 rng(32);
  const auto n = static_cast<Eigen::Index>(model.dof());
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd q = random_vector(rng, n, 2.0);
    sim.set_state(q, VectorXd::Zero(n));
    ntvarm::forward_kinematics(model, data, q);
    for (std::size_t i = 0; i < model.dof(); ++i) {
      const ntvarm::Placement bullet = sim.link_placement(i);
      // Products of nine rotations and Bullet's quaternion conversions: ~1e-15, asserted at 1e-12.
      EXPECT_LT((bullet.rotation - data.base_to_link[i].rotation).norm(), 1e-12) << "link " << i;
      EXPECT_LT((bullet.translation - data.base_to_link[i].translation).norm(), 1e-12) << "link " << i;
    }
  }
}

TEST(BulletArmTree, ChangingTheHandsInertiaMovesBothFingers) {
  // set_link_inertia re-expresses every child's offsets in the changed link's Bullet frame.
  Model model = gripper_arm();
  BulletArm sim(model, 1e-3);
  ntvarm::RigidBodyInertia hand = model.links[6].inertia;
  hand.mass += 0.5;
  hand.com += ntvarm::Vec3(0.01, -0.02, 0.03);
  sim.set_link_inertia(6, hand);
  model.links[6].inertia = hand;
  ntvarm::Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(33);
  const VectorXd q = random_vector(rng, n, 1.0);
  sim.set_state(q, VectorXd::Zero(n));
  ntvarm::forward_kinematics(model, data, q);
  for (std::size_t i : {7u, 8u}) {
    EXPECT_LT((sim.link_placement(i).translation - data.base_to_link[i].translation).norm(), 1e-12) << i;
  }
}

}  // namespace
