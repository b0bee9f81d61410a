// Dynamics of kinematic trees (robots/test/gripper_arm.urdf: a seven-joint arm whose hand carries two
// prismatic fingers) and of the reduced models built from them (lock, chain).
#include <gtest/gtest.h>

#include <random>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/model/reduced_model.hpp"

namespace ntvarm {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string test_robot(const std::string& file) { return std::string(NTVARM_TEST_ROBOTS_DIR) + "/" + file; }

VectorXd random_vector(std::mt19937& rng, Eigen::Index n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

double scale_of(const VectorXd& v) { return std::max(1.0, v.cwiseAbs().maxCoeff()); }

TEST(TreeModel, GripperArmIsADepthFirstTree) {
  const Model model = load_robot(test_robot("gripper_arm.urdf"));
  ASSERT_EQ(model.dof(), 9u);
  EXPECT_FALSE(model.is_chain());
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(model.parent(i), static_cast<int>(i) - 1);
  // Both fingers hang from the last arm link (the hand is welded to it).
  EXPECT_EQ(model.parent(7), 6);
  EXPECT_EQ(model.parent(8), 6);
  EXPECT_EQ(model.links[7].joint_type, JointType::Prismatic);
  std::vector<int> end;
  subtree_ends(model, end);
  EXPECT_EQ(end[0], 9);
  EXPECT_EQ(end[6], 9);
  EXPECT_EQ(end[7], 8);
  EXPECT_TRUE(supports(end, 6, 8));
  EXPECT_FALSE(supports(end, 7, 8));
}

TEST(TreeModel, CrbaEqualsTheColumnsOfRnea) {
  // Column i of M is rnea(q, 0, e_i) - G(q): Newton-Euler's forces and CRBA's composite bodies are two
  // constructions; round-off of a few hundred operations, 1e-12 relative (test_dynamics_fast_paths.cpp).
  const Model model = load_robot(test_robot("gripper_arm.urdf"));
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI);
    const MatrixXd m = inertia_matrix(model, data, q);
    const VectorXd g = gravity_torque(model, data, q);
    for (Eigen::Index i = 0; i < n; ++i) {
      const VectorXd column = rnea(model, data, q, VectorXd::Zero(n), VectorXd::Unit(n, i)) - g;
      EXPECT_LT((column - m.col(i)).cwiseAbs().maxCoeff(), 1e-12 * scale_of(m.diagonal())) << "column " << i;
    }
    // The two fingers are in different branches: neither moves the other.
    EXPECT_EQ(m(7, 8), 0.0);
    EXPECT_EQ(m(8, 7), 0.0);
  }
}

TEST(TreeModel, MdotMinusTwoVIsSkewOnTheTree) {
  const Model model = load_robot(test_robot("gripper_arm.urdf"));
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0);
    // M' by a central difference along qd: truncation h^2/6 |M'''| ~ 1e-10 |M| at h = 1e-5, roundoff
    // eps |M| / h ~ 2e-11 |M|.
    const double h = 1e-5;
    const MatrixXd mp = inertia_matrix(model, data, q + h * qd);
    const MatrixXd mm = inertia_matrix(model, data, q - h * qd);
    const MatrixXd m_dot = (mp - mm) / (2 * h);
    const MatrixXd n_mat = m_dot - 2 * coriolis_matrix(model, data, q, qd);
    const double scale = mp.norm() * std::max(1.0, qd.norm());
    EXPECT_LT((n_mat + n_mat.transpose()).cwiseAbs().maxCoeff(), 1e-8 * scale);
  }
}

// Torques of the full tree with the given joints held (at their positions, no velocity or acceleration),
// restricted to the other joints, against the reduced model's.
void expect_same_torques(const Model& full, const ReducedModel& reduced,
                         const std::vector<std::pair<std::size_t, double>>& held, int seed) {
  Data full_data(full), reduced_data(reduced.model);
  const auto n = static_cast<Eigen::Index>(full.dof());
  const auto r = static_cast<Eigen::Index>(reduced.model.dof());
  std::mt19937 rng(static_cast<unsigned>(seed));
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd qr = random_vector(rng, r, M_PI), qdr = random_vector(rng, r, 2.0),
                   qddr = random_vector(rng, r, 5.0);
    VectorXd q = VectorXd::Zero(n), qd = VectorXd::Zero(n), qdd = VectorXd::Zero(n);
    for (const auto& [j, value] : held) q(static_cast<Eigen::Index>(j)) = value;
    for (Eigen::Index i = 0; i < r; ++i) {
      const auto j = static_cast<Eigen::Index>(reduced.full_joint[static_cast<std::size_t>(i)]);
      q(j) = qr(i);
      qd(j) = qdr(i);
      qdd(j) = qddr(i);
    }
    const VectorXd tau_full = rnea(full, full_data, q, qd, qdd);
    const VectorXd tau_reduced = rnea(reduced.model, reduced_data, qr, qdr, qddr);
    for (Eigen::Index i = 0; i < r; ++i) {
      // The reduced model welds the held bodies by composing placements and inertias (a few hundred
      // operations more than the full recursion): 1e-12 relative.
      EXPECT_NEAR(tau_reduced(i),
                  tau_full(static_cast<Eigen::Index>(reduced.full_joint[static_cast<std::size_t>(i)])),
                  1e-12 * scale_of(tau_full))
          << "joint " << reduced.model.links[static_cast<std::size_t>(i)].joint_name;
    }
  }
}

TEST(ReducedModel, LockedFingersGiveTheTorquesOfTheTreeWithTheFingersHeld) {
  const Model full = load_robot(test_robot("gripper_arm.urdf"));
  const std::vector<std::pair<std::size_t, double>> held = {{7, 0.03}, {8, 0.01}};
  const ReducedModel reduced = lock_joints(full, held);
  ASSERT_EQ(reduced.model.dof(), 7u);
  EXPECT_TRUE(reduced.model.is_chain());
  expect_same_torques(full, reduced, held, 21);
}

TEST(ReducedModel, LockingAJointInTheMiddleReattachesItsChildren) {
  const Model full = load_robot(test_robot("gripper_arm.urdf"));
  const std::vector<std::pair<std::size_t, double>> held = {{3, -1.2}, {7, 0.02}};
  const ReducedModel reduced = lock_joints(full, held);
  ASSERT_EQ(reduced.model.dof(), 7u);
  EXPECT_EQ(reduced.model.parent(3), 2);  // arm_joint5 now hangs from arm_link3
  EXPECT_EQ(reduced.model.parent(6), 5);  // the right finger from arm_link7
  expect_same_torques(full, reduced, held, 22);
}

TEST(ReducedModel, ChainToOneFingerFreezesTheOtherAtZero) {
  const Model full = load_robot(test_robot("gripper_arm.urdf"));
  const ReducedModel reduced = extract_chain(full, kBaseParent, 8, {});
  ASSERT_EQ(reduced.model.dof(), 8u);
  EXPECT_TRUE(reduced.model.is_chain());
  EXPECT_EQ(reduced.model.links.back().joint_name, "finger_right_joint");
  expect_same_torques(full, reduced, {{7, 0.0}}, 23);
}

TEST(ReducedModel, ChainFromAMovingBaseHoldsTheJointsAboveIt) {
  const Model full = load_robot(test_robot("gripper_arm.urdf"));
  const std::vector<std::pair<std::size_t, double>> held = {{0, 0.4}, {1, -0.3}, {8, 0.02}};
  const ReducedModel reduced = extract_chain(full, 1, 7, held);  // arm_link2 .. finger_left
  ASSERT_EQ(reduced.model.dof(), 6u);
  EXPECT_EQ(reduced.model.links.front().joint_name, "arm_joint3");
  expect_same_torques(full, reduced, held, 24);
}

TEST(ReducedModel, BadLocksAreRefused) {
  const Model full = load_robot(test_robot("gripper_arm.urdf"));
  EXPECT_THROW(lock_joints(full, {{9, 0.0}}), std::invalid_argument);
  EXPECT_THROW(lock_joints(full, {{1, 0.0}, {1, 0.1}}), std::invalid_argument);
  EXPECT_THROW(lock_joints(full, {{1, std::nan("")}}), std::invalid_argument);
  std::vector<std::pair<std::size_t, double>> all;
  for (std::size_t i = 0; i < full.dof(); ++i) all.emplace_back(i, 0.0);
  EXPECT_THROW(lock_joints(full, all), std::invalid_argument);
  EXPECT_THROW(extract_chain(full, 7, 8, {}),
               std::invalid_argument);  // finger_right is not below finger_left
}

}  // namespace
}  // namespace ntvarm
