// The Bullet plant of spatial chains (six revolute joints, non-diagonal inertias, rotated joint frames, and
// the PUMA 560) against the core library's rigid-body algorithms.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/sim/bullet_arm.hpp"

namespace {

using Eigen::VectorXd;
using ntvarm::Mat3;
using ntvarm::Model;
using ntvarm::Vec3;
using ntvarm::sim::BulletArm;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Mat3 rotation(double angle, const Vec3& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Six revolute links, axes alternating z and y, joint frames turned about x on some links, centres of mass
// off the joint axes, and inertias whose principal axes are not the link axes (so Bullet's principal-frame
// representation is exercised on every link).
Model six_link_chain() {
  Model model;
  model.name = "chain6";
  model.gravity = Vec3(0.0, 0.0, -9.81);
  for (int i = 0; i < 6; ++i) {
    ntvarm::Link link;
    link.name = "link" + std::to_string(i);
    link.joint_name = "joint" + std::to_string(i);
    link.axis = i % 2 == 0 ? Vec3::UnitZ() : Vec3::UnitY();
    link.placement.translation = i == 0 ? Vec3(0.0, 0.0, 0.2) : Vec3(0.3, 0.0, 0.02);
    link.placement.rotation = rotation(0.3 * (i % 3), Vec3::UnitX());
    const double mass = 3.0 - 0.4 * i;
    link.inertia.mass = mass;
    link.inertia.com = Vec3(0.15, 0.01 * (i + 1), -0.02);
    const Mat3 axes = rotation(0.4 + 0.2 * i, Vec3(1.0, 2.0, 3.0));
    link.inertia.inertia_com = axes * (mass / 3.0 * Vec3(0.004, 0.03, 0.032)).asDiagonal() * axes.transpose();
    model.links.push_back(link);
  }
  model.tool.translation = Vec3(0.1, 0.0, 0.0);
  return model;
}

std::vector<Model> test_models() { return {six_link_chain(), ntvarm::builtin_robot("puma560")}; }

VectorXd random_vector(std::mt19937& rng, Eigen::Index n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// One Bullet step from (q, qd) under tau: its velocity change is dt * q''(q, qd, tau).
VectorXd bullet_acceleration(BulletArm& sim, const VectorXd& q, const VectorXd& qd, const VectorXd& tau) {
  sim.set_state(q, qd);
  sim.step(tau);
  return (sim.state().qd - qd) / sim.dt();
}

// Round-off bound of the comparison: the core's CRBA + Cholesky and Bullet's ABA each give q'' to about
// cond(M) * eps * (|q''| + |M^-1| |tau - bias|), which is bounded by cond(M) * eps * |q''| times a small
// factor (100 covers the few dozen operations per entry); reading q'' back from Bullet as a velocity
// difference adds eps * |qd| / dt per entry (a few times).
double acceleration_tolerance(const Eigen::MatrixXd& m, const VectorXd& qdd, const VectorXd& qd,
                              const VectorXd& tau, double dt) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  const double condition = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
  const double scale = qdd.cwiseAbs().maxCoeff() + tau.cwiseAbs().maxCoeff() / eig.eigenvalues().minCoeff();
  return 100.0 * condition * kEps * scale + 10.0 * kEps * (qd.cwiseAbs().maxCoeff() + 1.0) / dt;
}

}  // namespace

TEST(BulletArmChain, AccelerationMatchesCoreForwardDynamics) {
  for (const Model& model : test_models()) {
    ntvarm::Data data(model);
    BulletArm sim(model, 1e-3);
    std::mt19937 rng(7);
    double worst = 0.0;
    const auto n = static_cast<Eigen::Index>(model.dof());
    for (int trial = 0; trial < 50; ++trial) {
      const VectorXd q = random_vector(rng, n, 3.0);
      const VectorXd qd = random_vector(rng, n, 2.0);
      const VectorXd tau = random_vector(rng, n, 5.0);
      const VectorXd qdd_core = ntvarm::forward_dynamics(model, data, q, qd, tau);
      const Eigen::MatrixXd m = ntvarm::inertia_matrix(model, data, q);
      const VectorXd qdd_bullet = bullet_acceleration(sim, q, qd, tau);
      const double tolerance = acceleration_tolerance(m, qdd_core, qd, tau, sim.dt());
      const double error = (qdd_bullet - qdd_core).cwiseAbs().maxCoeff();
      worst = std::max(worst, error / tolerance);
      ASSERT_LT(error, tolerance) << model.name << " trial " << trial << "\nbullet " << qdd_bullet.transpose()
                                  << "\ncore   " << qdd_core.transpose();
    }
    std::printf("%s: Bullet q'' vs core forward dynamics, worst error / tolerance = %.3g\n",
                model.name.c_str(), worst);
  }
}

// Bullet's link frames (centre of mass, principal axes) mapped back to the model's link frames give the
// core's forward kinematics; and Bullet's kinetic energy (its own diagonal inertias) equals 1/2 qd^T M qd.
// Round-off of products of six rotations and the quaternion conversions: ~1e-15; asserted at 1e-12 (m, and
// relative energy).
TEST(BulletArmChain, KinematicsAndKineticEnergyMatchCore) {
  for (const Model& model : test_models()) {
    ntvarm::Data data(model);
    BulletArm sim(model, 1e-3);
    std::mt19937 rng(11);
    const auto n = static_cast<Eigen::Index>(model.dof());
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = random_vector(rng, n, 3.0);
      const VectorXd qd = random_vector(rng, n, 2.0);
      sim.set_state(q, qd);
      ntvarm::forward_kinematics(model, data, q);
      for (std::size_t i = 0; i < model.dof(); ++i) {
        const ntvarm::Placement bullet = sim.link_placement(i);
        EXPECT_LT((bullet.rotation - data.base_to_link[i].rotation).norm(), 1e-12)
            << model.name << " link " << i;
        EXPECT_LT((bullet.translation - data.base_to_link[i].translation).norm(), 1e-12)
            << model.name << " link " << i;
      }
      const double kinetic = ntvarm::kinetic_energy(model, data, q, qd);
      EXPECT_NEAR(sim.kinetic_energy(), kinetic, 1e-12 * kinetic) << model.name;
    }
  }
}

// Payload change on a spatial chain: set_link_inertia moves the centre of mass and turns the principal axes
// of a middle link (so its child's offsets and rotation, expressed in the Bullet frame of this link, change
// too) and of the last link; the acceleration then matches the core's forward dynamics of the changed model
// (same tolerance).
TEST(BulletArmChain, SetLinkInertiaMatchesChangedModel) {
  Model model = six_link_chain();
  BulletArm sim(model, 1e-3);
  std::mt19937 rng(3);
  const auto n = static_cast<Eigen::Index>(model.dof());
  const VectorXd q = random_vector(rng, n, 2.0);
  const VectorXd qd = random_vector(rng, n, 1.5);
  const VectorXd tau = random_vector(rng, n, 4.0);
  for (const std::size_t link : {std::size_t{2}, std::size_t{5}}) {
    ntvarm::RigidBodyInertia payload;
    payload.mass = 4.5;
    payload.com = Vec3(0.05, -0.04, 0.08);
    const Mat3 axes = rotation(1.1, Vec3(-1.0, 0.5, 2.0));
    payload.inertia_com = axes * Vec3(0.01, 0.02, 0.025).asDiagonal() * axes.transpose();
    sim.set_state(q, qd);
    sim.set_link_inertia(link, payload);
    EXPECT_EQ(sim.state().q, q);
    EXPECT_EQ(sim.state().qd, qd);
    model.links[link].inertia = payload;
    ntvarm::Data data(model);
    const VectorXd qdd_core = ntvarm::forward_dynamics(model, data, q, qd, tau);
    const Eigen::MatrixXd m = ntvarm::inertia_matrix(model, data, q);
    const VectorXd qdd_bullet = bullet_acceleration(sim, q, qd, tau);
    EXPECT_LT((qdd_bullet - qdd_core).cwiseAbs().maxCoeff(),
              acceleration_tolerance(m, qdd_core, qd, tau, 1e-3))
        << "link " << link << "\nbullet " << qdd_bullet.transpose() << "\ncore   " << qdd_core.transpose();
    // The kinematics must not move when only mass properties change.
    ntvarm::forward_kinematics(model, data, q);
    sim.set_state(q, qd);
    EXPECT_LT((sim.link_placement(5).translation - data.base_to_link[5].translation).norm(), 1e-12);
  }
}

// 3. Energy drift of the torque-free swing under gravity from rest.
//
// One step x = (q, v) -> (q + h v + h^2 a, v + h a) differs from the exact flow by dq = (h^2/2) a and
// dv = -(h^2/2) a', so the energy E = 1/2 v^T M v + V changes per step by (h^2/2) (E_q . a - p . a') +
// O(h^3), p = M v. Lagrange's equation p' = dL/dq = 1/2 v^T M_q v - V_q gives E_q = -p' + (v^T M_qi v)_i,
// hence
//     E_q . a - p . a' = -d/dt (p . a) + r,     r = sum_i a_i v^T (dM/dq_i) v.
// Summed over the steps:  E(t) - E(0) = (h/2) [ -(p.a)(t) + (p.a)(0) + int_0^t r ] + O(h^2).
// For a constant M, r = 0 and the error stays bounded (the symplectic case); with M(q) the integral of r can
// grow linearly in t, but the error is O(h) at fixed t. Bound asserted, from rest (p(0) = 0):
//     |E(t) - E(0)| <= (h/2) (max |p.a| + int_0^t |r|) (1 + 10 h Omega),
// the last factor covering the O(h^2) remainder relative to the O(h) term (Omega = max |a| / max |v|, the
// trajectory's frequency scale, a few rad/s; 10 h Omega ~ 5 %). p, a, r are evaluated along the simulated
// trajectory with the core's M and dM/dq and Bullet's own a = (v_k+1 - v_k) / h. (In energy-scale terms
// |p.a| ~ E_s Omega and |r| ~ E_s Omega^2, E_s the potential energy released, so |dE| / E_s <~ h Omega (1 +
// Omega t); that form is far looser than the trajectory-evaluated bound, so it is only reported.) Also
// asserted: the leading-order prediction (h/2)(-(p.a)(t) + int r) matches the measured drift to O(h^2)
// (within 10 h Omega of the bound), and halving h halves the drift (first order, within 10 %) over the first
// 2 s. The ratio is not taken over all 5 s: the swing is chaotic, the runs at h and h/2 separate like h
// e^(lambda t) and after ~3 s (a whip of the distal links at t ~ 3.5 s) they are different motions whose
// drifts do not compare.
namespace {

struct DriftRun {
  double max_drift = 0.0;             // max_t |E(t) - E(0)|
  double max_drift_early = 0.0;       // the same over t <= 2 s
  double bound = 0.0;                 // the leading-order bound at the worst time, incl. the remainder factor
  double max_prediction_error = 0.0;  // max_t |drift - leading-order prediction|
  double energy_scale = 0.0;          // potential energy released, max_t (V(0) - V(t))
  double omega = 0.0;
};

DriftRun energy_drift(const Model& model, const VectorXd& q0, double h, double duration) {
  ntvarm::Data data(model);
  BulletArm sim(model, h);
  sim.set_state(q0, VectorXd::Zero(q0.size()));
  const VectorXd zero = VectorXd::Zero(q0.size());
  const double potential0 = ntvarm::potential_energy(model, data, q0);
  const double energy0 = potential0;
  const int steps = static_cast<int>(std::lround(duration / h));
  std::vector<double> drift, pa, int_r, int_abs_r;
  double max_a = 0.0, max_v = 0.0, sum_r = 0.0, sum_abs_r = 0.0;
  DriftRun run;
  ntvarm::sim::JointState x = sim.state();
  for (int k = 0; k < steps; ++k) {
    const double potential = ntvarm::potential_energy(model, data, x.q);
    run.energy_scale = std::max(run.energy_scale, potential0 - potential);
    drift.push_back(ntvarm::kinetic_energy(model, data, x.q, x.qd) + potential - energy0);
    sim.step(zero);
    const ntvarm::sim::JointState next = sim.state();
    const VectorXd a = (next.qd - x.qd) / h;
    const Eigen::MatrixXd& m = ntvarm::inertia_matrix(model, data, x.q);
    pa.push_back((m * x.qd).dot(a));
    ntvarm::inertia_matrix_derivatives(model, data, x.q);
    double r = 0.0;
    for (Eigen::Index i = 0; i < a.size(); ++i)
      r += a[i] * x.qd.dot(data.dM[static_cast<std::size_t>(i)] * x.qd);
    int_r.push_back(sum_r);
    int_abs_r.push_back(sum_abs_r);
    sum_r += h * r;
    sum_abs_r += h * std::abs(r);
    max_a = std::max(max_a, a.cwiseAbs().maxCoeff());
    max_v = std::max(max_v, x.qd.cwiseAbs().maxCoeff());
    x = next;
  }
  run.omega = max_a / max_v;
  const double remainder = 1.0 + 10.0 * h * run.omega;
  double max_pa = 0.0;
  for (std::size_t k = 0; k < drift.size(); ++k) {
    max_pa = std::max(max_pa, std::abs(pa[k]));
    const double bound = 0.5 * h * (max_pa + int_abs_r[k]) * remainder;
    if (static_cast<double>(k) * h <= 2.0)
      run.max_drift_early = std::max(run.max_drift_early, std::abs(drift[k]));
    if (std::abs(drift[k]) > run.max_drift) {
      run.max_drift = std::abs(drift[k]);
      run.bound = bound;
    }
    const double prediction = 0.5 * h * (-pa[k] + int_r[k]);
    run.max_prediction_error = std::max(run.max_prediction_error, std::abs(drift[k] - prediction));
  }
  return run;
}

}  // namespace

TEST(BulletArmChain, EnergyDriftOfFreeSwingIsFirstOrderAndBounded) {
  const Model model = six_link_chain();
  VectorXd q0(6);
  q0 << 0.3, 0.2, -0.4, 0.5, 0.7, -0.3;
  const double duration = 5.0;
  const DriftRun coarse = energy_drift(model, q0, 1e-3, duration);
  const DriftRun fine = energy_drift(model, q0, 0.5e-3, duration);
  std::printf(
      "chain6 free swing 5 s: |dE| max %.3g J at 1 ms (bound %.3g J, prediction error %.3g J), %.3g J at 0.5 "
      "ms"
      " (bound %.3g J); first 2 s: %.3g J vs %.3g J (ratio %.3f); energy scale %.3g J, Omega %.3g rad/s,"
      " |dE|/E_s = %.3g\n",
      coarse.max_drift, coarse.bound, coarse.max_prediction_error, fine.max_drift, fine.bound,
      coarse.max_drift_early, fine.max_drift_early, coarse.max_drift_early / fine.max_drift_early,
      coarse.energy_scale, coarse.omega, coarse.max_drift / coarse.energy_scale);
  EXPECT_LE(coarse.max_drift, coarse.bound);
  EXPECT_LE(fine.max_drift, fine.bound);
  EXPECT_NEAR(coarse.max_drift_early / fine.max_drift_early, 2.0, 0.2);
  EXPECT_LE(coarse.max_prediction_error, 10.0 * 1e-3 * coarse.omega * coarse.bound);
}
