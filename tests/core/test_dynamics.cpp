// Rigid-body dynamics against closed forms (Appendix A), internal identities and Orocos KDL.
#include <gtest/gtest.h>

#include <cmath>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <random>

#include "../support/kdl_chain.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {

// Test names print the robot, not the bytes of the Model.
void PrintTo(const Model& model, std::ostream* os) { *os << model.name; }

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd random_vector(std::mt19937& rng, Eigen::Index n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

// Appendix A closed forms with l1 = 0.7, l2 = 0.5, m1 = 10, m2 = 5, g = 9.8.
struct TwoLinkClosedForm {
  double l1 = 0.7, l2 = 0.5, m1 = 10.0, m2 = 5.0, g = 9.8;
  MatrixXd M(const VectorXd& q) const {
    MatrixXd m(2, 2);
    const double c2 = std::cos(q(1));
    m << (2 * l1 * c2 + l2) * l2 * m2 + l1 * l1 * (m1 + m2), l2 * l2 * m2 + l1 * l2 * c2 * m2,
        l2 * l2 * m2 + l1 * l2 * c2 * m2, l2 * l2 * m2;
    return m;
  }
  MatrixXd V(const VectorXd& q, const VectorXd& qd) const {  // the skew-consistent form of Appendix A
    const double h = l1 * l2 * m2 * std::sin(q(1));
    MatrixXd v(2, 2);
    v << -h * qd(1), -h * (qd(0) + qd(1)), h * qd(0), 0.0;
    return v;
  }
  VectorXd G(const VectorXd& q) const {
    VectorXd gv(2);
    gv << g * (m2 * l2 * std::cos(q(0) + q(1)) + (m1 + m2) * l1 * std::cos(q(0))),
        m2 * l2 * g * std::cos(q(0) + q(1));
    return gv;
  }
};

TEST(TwoLinkClosedForm, GeneralAlgorithmsMatchAppendixA) {
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  const TwoLinkClosedForm closed;
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const VectorXd q = random_vector(rng, 2, M_PI), qd = random_vector(rng, 2, 3.0),
                   qdd = random_vector(rng, 2, 10.0);
    // Entries are O(10) (kg m^2, N m); 1e-12 absolute is a few ulps of those.
    EXPECT_LT((inertia_matrix(model, data, q) - closed.M(q)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((inertia_matrix_jacobian_sum(model, data, q) - closed.M(q)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((coriolis_matrix(model, data, q, qd) - closed.V(q, qd)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((gravity_torque(model, data, q) - closed.G(q)).cwiseAbs().maxCoeff(), 1e-12);
    const VectorXd tau = closed.M(q) * qdd + closed.V(q, qd) * qd + closed.G(q);
    EXPECT_LT((rnea(model, data, q, qd, qdd) - tau).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(TwoLinkClosedForm, OnlyTheChristoffelFormIsSkewConsistent) {
  // Appendix A: V_* qd = V qd, but only V satisfies x^T (M' - 2V) x = 0.
  const TwoLinkClosedForm c;
  const VectorXd q = (VectorXd(2) << 0.3, 1.1).finished(), qd = (VectorXd(2) << 0.7, -1.3).finished();
  const double h = c.l1 * c.l2 * c.m2 * std::sin(q(1));
  MatrixXd v_star(2, 2);
  v_star << -2 * h * qd(1), -h * qd(1), h * qd(0), 0.0;
  MatrixXd m_dot(2, 2);  // dM/dq2 * qd2
  const double dm = -c.l1 * c.l2 * c.m2 * std::sin(q(1)) * qd(1);
  m_dot << 2 * dm, dm, dm, 0.0;
  EXPECT_NEAR(((v_star - c.V(q, qd)) * qd).norm(), 0.0, 1e-12);
  const VectorXd x = (VectorXd(2) << 1.0, 0.5).finished();
  EXPECT_NEAR(x.dot((m_dot - 2 * c.V(q, qd)) * x), 0.0, 1e-12);
  EXPECT_GT(std::abs(x.dot((m_dot - 2 * v_star) * x)), 1e-2);
}

std::vector<Model> all_models() {
  std::vector<Model> models;
  for (const auto& name : robot_names()) models.push_back(load_robot(name));
  for (const char* extra : {"panda"}) {
    bool present = false;
    for (const auto& m : models) present = present || m.name == extra;
    if (!present) models.push_back(load_robot(extra));
  }
  // Kinematic trees and the other joint kinds (robots/test/).
  for (const char* file : {"gripper_arm.urdf", "fixed_between.urdf", "continuous_prismatic.urdf"}) {
    models.push_back(load_robot(std::string(NTVARM_TEST_ROBOTS_DIR) + "/" + file));
  }
  return models;
}

class EveryRobot : public ::testing::TestWithParam<Model> {};

double scale_of(const VectorXd& v) { return std::max(1.0, v.cwiseAbs().maxCoeff()); }

TEST_P(EveryRobot, NewtonEulerEqualsLagrangeForm) {
  const Model& model = GetParam();
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   qdd = random_vector(rng, n, 5.0);
    const VectorXd tau = rnea(model, data, q, qd, qdd);
    const MatrixXd m = inertia_matrix(model, data, q);
    const MatrixXd v = coriolis_matrix(model, data, q, qd);
    const VectorXd g = gravity_torque(model, data, q);
    const VectorXd lagrange = m * qdd + v * qd + g;
    // Two of our constructions of the same sum: round-off of a few hundred operations on O(scale) terms
    // (test_dynamics_fast_paths.cpp's derivation), 1e-12 relative.
    EXPECT_LT((tau - lagrange).cwiseAbs().maxCoeff(), 1e-12 * scale_of(tau)) << model.name;
    // CRBA against the Jacobian sum (7.20): two independent constructions of M.
    EXPECT_LT((m - inertia_matrix_jacobian_sum(model, data, q)).cwiseAbs().maxCoeff(),
              1e-12 * scale_of(m.diagonal()));
    // Symmetric positive definite.
    EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale_of(m.diagonal()));
    EXPECT_EQ(Eigen::LLT<MatrixXd>(m).info(), Eigen::Success) << model.name;
  }
}

TEST_P(EveryRobot, SkewSymmetryWithFiniteDifferenceMdot) {
  const Model& model = GetParam();
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   x = random_vector(rng, n, 1.0);
    // Central difference M' = (M(q + h qd) - M(q - h qd)) / 2h has truncation error h^2/6 |M'''|, with |M'''|
    // of the order of |M| |qd|^3 for links of unit scale; with h = 1e-5 that is ~1e-10 |M|, well above
    // roundoff (eps |M| / h ~ 2e-11 |M|).
    const double h = 1e-5;
    const MatrixXd mp = inertia_matrix(model, data, q + h * qd);
    const MatrixXd mm = inertia_matrix(model, data, q - h * qd);
    const MatrixXd m_dot = (mp - mm) / (2 * h);
    const MatrixXd v = coriolis_matrix(model, data, q, qd);
    const double m_scale = inertia_matrix(model, data, q).norm() * std::pow(std::max(1.0, qd.norm()), 3);
    EXPECT_LT(std::abs(x.dot((m_dot - 2 * v) * x)), 1e-8 * m_scale * x.squaredNorm()) << model.name;
    // Analytic dM/dq against finite differences along each coordinate.
    inertia_matrix_derivatives(model, data, q);
    for (Eigen::Index k = 0; k < n; ++k) {
      VectorXd dq = VectorXd::Zero(n);
      dq(k) = h;
      const MatrixXd m_plus = inertia_matrix(model, data, q + dq);  // copies: both calls return data.M
      const MatrixXd fd = (m_plus - inertia_matrix(model, data, q - dq)) / (2 * h);
      inertia_matrix_derivatives(model, data, q);
      EXPECT_LT((data.dM[static_cast<std::size_t>(k)] - fd).cwiseAbs().maxCoeff(), 1e-8 * m_scale)
          << model.name;
    }
    // M' = sum_k dM/dq_k qd_k equals the finite difference (chain rule).
    MatrixXd m_dot_analytic = MatrixXd::Zero(n, n);
    for (Eigen::Index k = 0; k < n; ++k) m_dot_analytic += data.dM[static_cast<std::size_t>(k)] * qd(k);
    EXPECT_LT((m_dot_analytic - m_dot).cwiseAbs().maxCoeff(), 1e-8 * m_scale);
    // Exact skew-symmetry with the analytic M'.
    const MatrixXd n_mat = m_dot_analytic - 2 * v;
    EXPECT_LT((n_mat + n_mat.transpose()).cwiseAbs().maxCoeff(), 1e-12 * m_scale);
  }
}

TEST_P(EveryRobot, CoriolisTensorMatchesMatrix) {
  const Model& model = GetParam();
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   x = random_vector(rng, n, 1.0);
    const VectorXd vx = coriolis_matrix(model, data, q, qd) * x;
    const VectorXd vmx = coriolis_tensor_matrix(model, data, q) * kronecker(qd, x);  // Property 6.3
    EXPECT_LT((vx - vmx).cwiseAbs().maxCoeff(), 1e-12 * scale_of(vx));
  }
}

TEST_P(EveryRobot, PassivityRneaIsMaPlusVvPlusG) {
  const Model& model = GetParam();
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0);
    const VectorXd vr = random_vector(rng, n, 2.0), ar = random_vector(rng, n, 5.0);
    const VectorXd expected = inertia_matrix(model, data, q) * ar + coriolis_matrix(model, data, q, qd) * vr +
                              gravity_torque(model, data, q);
    const VectorXd got = passivity_rnea(model, data, q, qd, vr, ar);
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12 * scale_of(expected)) << model.name;  // as above
  }
}

TEST_P(EveryRobot, RegressorTimesParametersIsNewtonEuler) {
  const Model& model = GetParam();
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  const VectorXd zeta = inertial_parameters(model);
  std::mt19937 rng(6);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   qdd = random_vector(rng, n, 5.0);
    const VectorXd tau = rnea(model, data, q, qd, qdd);
    const VectorXd y_zeta = regressor(model, data, q, qd, qdd) * zeta;
    EXPECT_LT((tau - y_zeta).cwiseAbs().maxCoeff(), 1e-12 * scale_of(tau)) << model.name;  // as above
    // Momentum split (7.32): Y_p zeta = M qd, and d/dt(M qd) - b = tau with d/dt along (qd, qdd).
    momentum_regressors(model, data, q, qd);
    const MatrixXd yp = data.Y_momentum, yb = data.Y_remainder;
    const MatrixXd m = inertia_matrix(model, data, q);
    EXPECT_LT((yp * zeta - m * qd).cwiseAbs().maxCoeff(), 1e-12 * scale_of(m * qd));
    const double h = 1e-6;  // central difference of p along the motion: error ~h^2 |p'''| ~1e-12 relative
    momentum_regressors(model, data, q + h * qd + 0.5 * h * h * qdd, qd + h * qdd);
    const VectorXd p_plus = data.Y_momentum * zeta;
    momentum_regressors(model, data, q - h * qd + 0.5 * h * h * qdd, qd - h * qdd);
    const VectorXd p_minus = data.Y_momentum * zeta;
    const VectorXd p_dot = (p_plus - p_minus) / (2 * h);
    EXPECT_LT((p_dot - yb * zeta - tau).cwiseAbs().maxCoeff(), 1e-7 * scale_of(tau)) << model.name;
  }
}

TEST_P(EveryRobot, MatchesKdl) {
  // KDL's tree solver for every robot (a chain is a tree), its chain solvers where the robot is a chain:
  // inverse dynamics, M (JntToMass), the Coriolis vector V(qd, q) qd (JntToCoriolis, which checks V and
  // V_m against code that does not share ours) and G (JntToGravity). Tolerance: two independent O(n)
  // recursions in double precision on numbers of order one, each a few hundred ulps of the largest term
  // (~1e-13 relative, as in test_dynamics_fast_paths.cpp); 1e-12 relative keeps a margin for KDL's
  // different operation order and still catches any wrong term (a wrong axis, sign or frame is O(1)).
  constexpr double kTol = 1e-12;
  const Model& model = GetParam();
  Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  const KDL::Tree tree = testing::kdl_tree(model);
  ASSERT_EQ(tree.getNrOfJoints(), static_cast<unsigned>(n));
  KDL::TreeIdSolver_RNE tree_id(tree, testing::to_kdl(model.gravity));
  const bool chain_robot = model.is_chain();
  const KDL::Chain chain = chain_robot ? testing::kdl_chain(model) : KDL::Chain();
  KDL::ChainIdSolver_RNE id(chain, testing::to_kdl(model.gravity));
  KDL::ChainDynParam dyn(chain, testing::to_kdl(model.gravity));
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   qdd = random_vector(rng, n, 5.0);
    const VectorXd tau = rnea(model, data, q, qd, qdd);
    KDL::JntArray tau_tree(static_cast<unsigned>(n));
    ASSERT_GE(tree_id.CartToJnt(testing::to_kdl(q), testing::to_kdl(qd), testing::to_kdl(qdd),
                                KDL::WrenchMap(), tau_tree),
              0);
    EXPECT_LT((tau - tau_tree.data).cwiseAbs().maxCoeff(), kTol * scale_of(tau)) << model.name;
    if (!chain_robot) continue;
    KDL::JntArray tau_kdl(static_cast<unsigned>(n));
    KDL::Wrenches no_external(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(
        id.CartToJnt(testing::to_kdl(q), testing::to_kdl(qd), testing::to_kdl(qdd), no_external, tau_kdl), 0);
    EXPECT_LT((tau - tau_kdl.data).cwiseAbs().maxCoeff(), kTol * scale_of(tau)) << model.name;
    KDL::JntSpaceInertiaMatrix m_kdl(static_cast<unsigned>(n));
    ASSERT_GE(dyn.JntToMass(testing::to_kdl(q), m_kdl), 0);
    const MatrixXd m = inertia_matrix(model, data, q);
    EXPECT_LT((m - m_kdl.data).cwiseAbs().maxCoeff(), kTol * scale_of(m.diagonal())) << model.name;
    KDL::JntArray coriolis_kdl(static_cast<unsigned>(n)), gravity_kdl(static_cast<unsigned>(n));
    ASSERT_GE(dyn.JntToCoriolis(testing::to_kdl(q), testing::to_kdl(qd), coriolis_kdl), 0);
    ASSERT_GE(dyn.JntToGravity(testing::to_kdl(q), gravity_kdl), 0);
    const VectorXd vqd = coriolis_matrix(model, data, q, qd) * qd;
    EXPECT_LT((vqd - coriolis_kdl.data).cwiseAbs().maxCoeff(), kTol * scale_of(vqd)) << model.name;
    const VectorXd vm_qd = coriolis_tensor_matrix(model, data, q) * kronecker(qd, qd);  // Property 6.3
    EXPECT_LT((vm_qd - coriolis_kdl.data).cwiseAbs().maxCoeff(), kTol * scale_of(vm_qd)) << model.name;
    const VectorXd g = gravity_torque(model, data, q);
    EXPECT_LT((g - gravity_kdl.data).cwiseAbs().maxCoeff(), kTol * scale_of(g)) << model.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, EveryRobot, ::testing::ValuesIn(all_models()),
                         [](const ::testing::TestParamInfo<Model>& info) { return info.param.name; });

TEST(Dynamics, WrongSizesThrow) {
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  EXPECT_THROW(rnea(model, data, VectorXd::Zero(3), VectorXd::Zero(2), VectorXd::Zero(2)),
               std::invalid_argument);
  EXPECT_THROW(inertia_matrix(model, data, VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(coriolis_matrix(model, data, VectorXd::Zero(2), VectorXd::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm
