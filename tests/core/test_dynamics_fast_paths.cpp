// The dynamics recursions take shortcuts: revolute joints about the link's own z axis skip the general axis
// algebra, exactly-zero joint offsets skip their lever-arm terms, and Newton-Euler runs in 3-vectors. This
// checks them against a plain 6-D spatial-algebra implementation (Featherstone's form with the primitives of
// ntvarm/model/spatial.hpp, no shortcuts) and against Orocos KDL on random chains that mix every joint kind:
// revolute about z, x, -y, a skew axis and an axis a rounding error away from z, prismatic along z and along
// a skew axis, with zero and non-zero offsets.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <random>
#include <vector>

#include "../../core/src/dynamics/joint_step.hpp"
#include "../../core/src/dynamics/x_turn_chain.hpp"
#include "../support/kdl_chain.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/filtered_regressor.hpp"

namespace ntvarm {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---------------------------------------------------------------------------------------------------------
// Reference: the textbook 6-D recursions.

Placement joint_transform(const Link& link, double q) {
  Placement j;
  if (link.joint_type == JointType::Revolute) {
    j.rotation = Eigen::AngleAxisd(q, link.axis).toRotationMatrix();
  } else {
    j.translation = link.axis * q;
  }
  return link.placement * j;
}

Vec6 motion_subspace(const Link& link) {
  Vec6 s = Vec6::Zero();
  if (link.joint_type == JointType::Revolute) {
    s.head<3>() = link.axis;
  } else {
    s.tail<3>() = link.axis;
  }
  return s;
}

struct Reference {
  const Model& model;
  std::vector<Placement> x;  // link i in its parent
  std::vector<Vec6> s, v, a;

  Reference(const Model& m, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) : model(m) {
    Vec6 a0 = Vec6::Zero();
    a0.tail<3>() = -model.gravity;
    for (std::size_t i = 0; i < model.dof(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      x.push_back(joint_transform(model.links[i], q(ii)));
      s.push_back(motion_subspace(model.links[i]));
      const Vec6 vp = i == 0 ? Vec6::Zero() : x[i].act_inv_motion(v[i - 1]);
      const Vec6 ap = x[i].act_inv_motion(i == 0 ? a0 : a[i - 1]);
      v.push_back(vp + s[i] * qd(ii));
      a.push_back(ap + s[i] * qdd(ii) + cross_motion(v[i], s[i] * qd(ii)));
    }
  }

  VectorXd rnea() const {
    const std::size_t n = model.dof();
    std::vector<Vec6> f(n);
    for (std::size_t i = 0; i < n; ++i) {
      const RigidBodyInertia& in = model.links[i].inertia;
      f[i] = in.apply(a[i]) + cross_force(v[i], in.apply(v[i]));
    }
    VectorXd tau(static_cast<Eigen::Index>(n));
    for (std::size_t k = n; k-- > 0;) {
      tau(static_cast<Eigen::Index>(k)) = s[k].dot(f[k]);
      if (k > 0) f[k - 1] += x[k].act_force(f[k]);
    }
    return tau;
  }

  MatrixXd inertia_matrix() const {
    const std::size_t n = model.dof();
    std::vector<Mat6> ic(n);
    for (std::size_t i = 0; i < n; ++i) ic[i] = model.links[i].inertia.matrix();
    for (std::size_t i = n; i-- > 1;) {
      const Mat6 x_inv = x[i].inverse().motion_matrix();
      ic[i - 1] += x_inv.transpose() * ic[i] * x_inv;
    }
    MatrixXd m(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      Vec6 f = ic[i] * s[i];
      for (std::size_t j = i + 1; j-- > 0;) {
        if (j < i) f = x[j + 1].act_force(f);
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = s[j].dot(f);
        m(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = s[j].dot(f);
      }
    }
    return m;
  }

  // Y(j, block k) = (X_(k<-j) S_j)^T Yb_k, Yb_k the body regressor of f = I a + v x* I v.
  MatrixXd regressor() const {
    const std::size_t n = model.dof();
    MatrixXd y = MatrixXd::Zero(n, 10 * n);
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Matrix<double, 6, 10> yb = body_regressor(a[k]);
      const Eigen::Matrix<double, 6, 10> yv = body_regressor(v[k]);
      for (int c = 0; c < 10; ++c) yb.col(c) += cross_force(v[k], yv.col(c));
      for (std::size_t j = 0; j <= k; ++j) {
        y.block<1, 10>(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(10 * k)) =
            axis_in(j, k, s[j]).transpose() * yb;
      }
    }
    return y;
  }

  // Y_p(j, k) = s^T Yb(v_k), Y_b(j, k) = r^T Yb(v_k) - s^T Yb([0; -g_k]) with s = X_(k<-j) S_j,
  // r = X_(k<-j) (v_j x S_j).
  void momentum_regressors(MatrixXd& yp, MatrixXd& yb) const {
    const std::size_t n = model.dof();
    yp = yb = MatrixXd::Zero(n, 10 * n);
    Vec6 g = Vec6::Zero();
    g.tail<3>() = -model.gravity;
    for (std::size_t k = 0; k < n; ++k) {
      g = x[k].act_inv_motion(g);
      const Eigen::Matrix<double, 6, 10> bv = body_regressor(v[k]), bg = body_regressor(g);
      for (std::size_t j = 0; j <= k; ++j) {
        const Vec6 sk = axis_in(j, k, s[j]);
        const Vec6 rk = axis_in(j, k, cross_motion(v[j], s[j]));
        const auto jj = static_cast<Eigen::Index>(j);
        const auto block = static_cast<Eigen::Index>(10 * k);
        yp.block<1, 10>(jj, block) = sk.transpose() * bv;
        yb.block<1, 10>(jj, block) = rk.transpose() * bv - sk.transpose() * bg;
      }
    }
  }

  // A motion vector of frame j expressed in frame k >= j.
  Vec6 axis_in(std::size_t j, std::size_t k, Vec6 m) const {
    for (std::size_t l = j + 1; l <= k; ++l) m = x[l].act_inv_motion(m);
    return m;
  }
};

// ---------------------------------------------------------------------------------------------------------
// Random chains.

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

Vec3 random_vector3(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

VectorXd random_vector(std::mt19937& rng, Eigen::Index n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

enum class Kind {
  RevoluteZ,
  RevoluteX,
  RevoluteMinusY,
  RevoluteSkew,
  RevoluteNearlyZ,
  PrismaticZ,
  PrismaticSkew
};
constexpr Kind kKinds[] = {Kind::RevoluteZ,       Kind::RevoluteX,  Kind::RevoluteMinusY, Kind::RevoluteSkew,
                           Kind::RevoluteNearlyZ, Kind::PrismaticZ, Kind::PrismaticSkew};

// Chain of `kinds`; every third joint has a zero offset and every fourth an identity rotation.
Model random_chain(std::mt19937& rng, const std::vector<Kind>& kinds) {
  Model model;
  model.name = "random_chain";
  model.gravity = random_vector3(rng, 1.0).normalized() * 9.81;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    Link link;
    link.name = "link" + std::to_string(i);
    link.joint_name = "joint" + std::to_string(i);
    link.joint_type = JointType::Revolute;
    switch (kinds[i]) {
      case Kind::RevoluteZ:
        link.axis = Vec3::UnitZ();
        break;
      case Kind::RevoluteX:
        link.axis = Vec3::UnitX();
        break;
      case Kind::RevoluteMinusY:
        link.axis = -Vec3::UnitY();
        break;
      case Kind::RevoluteSkew:
        link.axis = random_vector3(rng, 1.0).normalized();
        break;
      case Kind::RevoluteNearlyZ:  // not exactly e_z, so it takes the general path
        link.axis = Vec3(1e-9, 0.0, 1.0).normalized();
        break;
      case Kind::PrismaticZ:
        link.joint_type = JointType::Prismatic;
        link.axis = Vec3::UnitZ();
        break;
      case Kind::PrismaticSkew:
        link.joint_type = JointType::Prismatic;
        link.axis = random_vector3(rng, 1.0).normalized();
        break;
    }
    link.placement.rotation = i % 4 == 3 ? Mat3::Identity() : random_rotation(rng);
    link.placement.translation = i % 3 == 2 ? Vec3::Zero() : random_vector3(rng, 0.5);
    link.inertia.mass = 0.5 + 4.5 * u(rng);
    link.inertia.com = random_vector3(rng, 0.3);
    // Principal moments satisfying the triangle inequality: c between |a - b| and a + b.
    const double a = 0.01 + 0.1 * u(rng), b = 0.01 + 0.1 * u(rng);
    const double c = std::abs(a - b) + (a + b - std::abs(a - b)) * (0.1 + 0.8 * u(rng));
    const Mat3 r = random_rotation(rng);
    link.inertia.inertia_com = r * Vec3(a, b, c).asDiagonal() * r.transpose();
    link.inertia.inertia_com = 0.5 * (link.inertia.inertia_com + link.inertia.inertia_com.transpose()).eval();
    model.links.push_back(link);
  }
  validate(model, "random chain");
  return model;
}

std::vector<Model> test_chains() {
  std::mt19937 rng(11);
  std::vector<Model> chains;
  // Each kind first in the chain (the base link is a special case of the recursions), then all mixed.
  for (Kind first : kKinds)
    chains.push_back(random_chain(rng, {first, Kind::RevoluteZ, Kind::PrismaticSkew}));
  std::vector<Kind> all(std::begin(kKinds), std::end(kKinds));
  chains.push_back(random_chain(rng, all));
  std::reverse(all.begin(), all.end());
  chains.push_back(random_chain(rng, all));
  std::vector<Kind> long_chain;
  for (int i = 0; i < 12; ++i) long_chain.push_back(kKinds[(5 * i + 1) % 7]);
  chains.push_back(random_chain(rng, long_chain));
  return chains;
}

double scale_of(const MatrixXd& m) { return std::max(1.0, m.cwiseAbs().maxCoeff()); }

// Both sides evaluate the same physics through O(n) recursions of a few dozen operations per link on
// numbers of order one (lengths <= 1 m, masses <= 5 kg, speeds <= 2 rad/s): rounding accumulates to a few
// hundred ulps of the largest entry at most, ~1e-13 relative; 1e-12 keeps a margin and still catches any
// wrong term (a wrong axis, sign or frame changes entries by O(1)).
constexpr double kTol = 1e-12;

TEST(DynamicsFastPaths, AgreeWithSpatialReferenceOnMixedChains) {
  std::mt19937 rng(12);
  for (const Model& model : test_chains()) {
    Data data(model);
    const auto n = static_cast<Eigen::Index>(model.dof());
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                     qdd = random_vector(rng, n, 5.0);
      const Reference ref(model, q, qd, qdd);
      const VectorXd tau = ref.rnea();
      EXPECT_LT((rnea(model, data, q, qd, qdd) - tau).cwiseAbs().maxCoeff(), kTol * scale_of(tau));
      const MatrixXd m = ref.inertia_matrix();
      EXPECT_LT((inertia_matrix(model, data, q) - m).cwiseAbs().maxCoeff(), kTol * scale_of(m));
      const MatrixXd y = ref.regressor();
      EXPECT_LT((regressor(model, data, q, qd, qdd) - y).cwiseAbs().maxCoeff(), kTol * scale_of(y));
      MatrixXd yp, yb;
      ref.momentum_regressors(yp, yb);
      momentum_regressors(model, data, q, qd);
      EXPECT_LT((data.Y_momentum - yp).cwiseAbs().maxCoeff(), kTol * scale_of(yp));
      EXPECT_LT((data.Y_remainder - yb).cwiseAbs().maxCoeff(), kTol * scale_of(yb));
      const VectorXd zero = VectorXd::Zero(n);
      const VectorXd g = Reference(model, q, zero, zero).rnea();
      EXPECT_LT((gravity_torque(model, data, q) - g).cwiseAbs().maxCoeff(), kTol * scale_of(g));
      // passivity_rnea with v_r = qd, a_r = qdd is Newton-Euler.
      EXPECT_LT((passivity_rnea(model, data, q, qd, qd, qdd) - tau).cwiseAbs().maxCoeff(),
                kTol * scale_of(tau));
    }
  }
}

TEST(DynamicsFastPaths, AgreeWithKdlOnMixedChains) {
  std::mt19937 rng(13);
  for (const Model& model : test_chains()) {
    Data data(model);
    const auto n = static_cast<Eigen::Index>(model.dof());
    const KDL::Chain chain = testing::kdl_chain(model);
    KDL::ChainIdSolver_RNE id(chain, testing::to_kdl(model.gravity));
    KDL::ChainDynParam dyn(chain, testing::to_kdl(model.gravity));
    const KDL::Wrenches no_external(chain.getNrOfSegments(), KDL::Wrench::Zero());
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                     qdd = random_vector(rng, n, 5.0);
      KDL::JntArray tau_kdl(static_cast<unsigned>(n));
      ASSERT_GE(
          id.CartToJnt(testing::to_kdl(q), testing::to_kdl(qd), testing::to_kdl(qdd), no_external, tau_kdl),
          0);
      EXPECT_LT((rnea(model, data, q, qd, qdd) - tau_kdl.data).cwiseAbs().maxCoeff(),
                kTol * scale_of(tau_kdl.data));
      KDL::JntSpaceInertiaMatrix m_kdl(static_cast<unsigned>(n));
      ASSERT_GE(dyn.JntToMass(testing::to_kdl(q), m_kdl), 0);
      EXPECT_LT((inertia_matrix(model, data, q) - m_kdl.data).cwiseAbs().maxCoeff(),
                kTol * scale_of(m_kdl.data));
    }
  }
}

TEST(DynamicsFastPaths, RegressorsTimesParametersAreTheDynamicsOnMixedChains) {
  std::mt19937 rng(14);
  for (const Model& model : test_chains()) {
    Data data(model);
    const auto n = static_cast<Eigen::Index>(model.dof());
    const VectorXd zeta = inertial_parameters(model);
    for (int trial = 0; trial < 10; ++trial) {
      const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                     qdd = random_vector(rng, n, 5.0);
      const VectorXd tau = rnea(model, data, q, qd, qdd);
      EXPECT_LT((regressor(model, data, q, qd, qdd) * zeta - tau).cwiseAbs().maxCoeff(),
                kTol * scale_of(tau));
      const VectorXd p = inertia_matrix(model, data, q) * qd;
      momentum_regressors(model, data, q, qd);
      EXPECT_LT((data.Y_momentum * zeta - p).cwiseAbs().maxCoeff(), kTol * scale_of(p));
    }
  }
}

// The filtered regressor (7.56) straight from its definition: momentum_regressors' full n x 10 n matrices
// through the filter, W = the unknown links' columns, F_* = (the whole filtered matrix) times the known
// parameters. FilteredRegressor forms only the unknown links' columns and gets F_* from O(n) recursions.
struct ReferenceFilter {
  const Model& model;
  Data data;
  std::vector<int> unknown;
  VectorXd known_parameters;
  double decay, hold, ramp_now, ramp_previous, sigma;
  MatrixXd yp_prev, yb_prev, lp_yp, lp_yb;
  VectorXd tau_prev, u;
  bool first = true;
  MatrixXd w;
  VectorXd known;

  ReferenceFilter(const Model& m, double sigma_, double dt, std::vector<int> unknown_)
      : model(m),
        data(m),
        unknown(std::move(unknown_)),
        known_parameters(inertial_parameters(m)),
        sigma(sigma_) {
    for (int link : unknown) known_parameters.segment(10 * link, 10).setZero();
    const double e = std::exp(-sigma * dt);
    decay = e;
    hold = (1.0 - e) / sigma;
    ramp_now = (sigma * dt - 1.0 + e) / (sigma * sigma * dt);
    ramp_previous = hold - ramp_now;
    const auto n = static_cast<Eigen::Index>(m.dof());
    lp_yp = lp_yb = MatrixXd::Zero(n, 10 * n);
    tau_prev = u = VectorXd::Zero(n);
  }

  void update(const VectorXd& q, const VectorXd& qd, const VectorXd& tau) {
    momentum_regressors(model, data, q, qd);
    if (!first) {
      lp_yp = decay * lp_yp + ramp_previous * yp_prev + ramp_now * data.Y_momentum;
      lp_yb = decay * lp_yb + ramp_previous * yb_prev + ramp_now * data.Y_remainder;
      u = decay * u + hold * tau_prev;
    }
    first = false;
    yp_prev = data.Y_momentum;
    yb_prev = data.Y_remainder;
    tau_prev = tau;
    const MatrixXd full = data.Y_momentum - sigma * lp_yp - lp_yb;
    w.resize(full.rows(), 10 * static_cast<Eigen::Index>(unknown.size()));
    for (std::size_t c = 0; c < unknown.size(); ++c)
      w.middleCols(10 * static_cast<Eigen::Index>(c), 10) = full.middleCols(10 * unknown[c], 10);
    known = full * known_parameters;
    // The magnitude of the terms F_* sums, the scale of its rounding error.
    known_scale = std::max(1.0, (full.cwiseAbs() * known_parameters.cwiseAbs()).maxCoeff());
  }
  double known_scale = 1.0;
};

TEST(DynamicsFastPaths, FilteredRegressorMatchesTheFullMatrixFilter) {
  std::mt19937 rng(16);
  std::vector<Model> models = test_chains();
  Model tree =
      test_chains().back();  // branches: links 3 and 7 hang off link 1, link 9 off link 7 beside link 8
  tree.links[3].parent = 1;
  tree.links[7].parent = 1;
  tree.links[9].parent = 7;
  validate(tree, "random tree");
  models.push_back(tree);
  for (const Model& model : models) {
    const int n = static_cast<int>(model.dof());
    for (const std::vector<int>& unknown :
         {std::vector<int>{n - 1}, std::vector<int>{0, n / 2}, std::vector<int>{0, 1, n - 1}}) {
      SCOPED_TRACE(model.name + ", " + std::to_string(unknown.size()) + " unknown links");
      FilteredRegressor filter(model, {10.0, 1e-3, unknown});
      ReferenceFilter ref(model, 10.0, 1e-3, unknown);
      for (int step = 0; step < 30; ++step) {
        const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                       tau = random_vector(rng, n, 5.0);
        filter.update(q, qd, tau);
        ref.update(q, qd, tau);
        // W takes the same operations on the same numbers; F_* sums the same terms in another order
        // (O(n) recursions against a 10 n-term dot product per row): kTol of the terms' magnitude.
        ASSERT_LT((filter.regressor() - ref.w).cwiseAbs().maxCoeff(), kTol * scale_of(ref.w));
        ASSERT_LT((filter.known_part() - ref.known).cwiseAbs().maxCoeff(), kTol * ref.known_scale);
        ASSERT_LT((filter.filtered_torque() - ref.u).cwiseAbs().maxCoeff(), kTol * scale_of(ref.u));
      }
      filter.reset();
      ReferenceFilter fresh(model, 10.0, 1e-3, unknown);
      const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0);
      filter.update(q, qd, qd);
      fresh.update(q, qd, qd);
      EXPECT_LT((filter.known_part() - fresh.known).cwiseAbs().maxCoeff(), kTol * fresh.known_scale);
    }
  }
}

// Revolute-z joints whose fixed rotation is the identity or a quarter turn about x, exactly and as URDF
// and DH tables round them (cos(pi/2) = 6.1e-17, a quaternion's 2.2e-16), take the signed-permutation path in
// the regressor's axis carry; a turn 1e-9 away from a quarter turn, a random rotation and the other joint
// kinds take the general one.
Model quarter_turn_chain(std::mt19937& rng) {
  const double h = M_PI / 2;
  Mat3 exact_plus = Mat3::Zero(), exact_minus = Mat3::Zero();
  exact_plus(0, 0) = exact_minus(0, 0) = 1.0;
  exact_plus(2, 1) = exact_minus(1, 2) = 1.0;
  exact_plus(1, 2) = exact_minus(2, 1) = -1.0;
  const std::vector<Mat3> rotations = {
      Mat3::Identity(),
      exact_plus,
      Eigen::AngleAxisd(-h, Vec3::UnitX()).toRotationMatrix(),
      Eigen::Quaterniond(Eigen::AngleAxisd(h, Vec3::UnitX())).toRotationMatrix(),
      exact_minus,
      Eigen::AngleAxisd(h + 1e-9, Vec3::UnitX()).toRotationMatrix(),
      Eigen::AngleAxisd(h, Vec3::UnitX()).toRotationMatrix(),
      random_rotation(rng),
      Eigen::Quaterniond(Eigen::AngleAxisd(-h, Vec3::UnitX())).toRotationMatrix(),
      exact_plus,
  };
  Model model = random_chain(rng, std::vector<Kind>(rotations.size(), Kind::RevoluteZ));
  for (std::size_t i = 0; i < rotations.size(); ++i) model.links[i].placement.rotation = rotations[i];
  model.links[6].axis = Vec3::UnitX();  // a quarter turn before a joint that is not about z: general
  model.links[4].placement.translation.setZero();
  validate(model, "quarter-turn chain");
  return model;
}

// rnea, regressor (and Y zeta = tau) and gravity_torque at 20 random states of `model` (a chain) against the
// textbook 6-D recursion and KDL's ChainIdSolver_RNE.
void expect_agreement_with_reference_and_kdl(const Model& model, std::mt19937& rng) {
  const auto n = static_cast<Eigen::Index>(model.dof());
  Data data(model);
  const KDL::Chain chain = testing::kdl_chain(model);
  KDL::ChainIdSolver_RNE id(chain, testing::to_kdl(model.gravity));
  const KDL::Wrenches no_external(chain.getNrOfSegments(), KDL::Wrench::Zero());
  const VectorXd zeta = inertial_parameters(model);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   qdd = random_vector(rng, n, 5.0);
    const Reference ref(model, q, qd, qdd);
    const VectorXd tau = ref.rnea();
    EXPECT_LT((rnea(model, data, q, qd, qdd) - tau).cwiseAbs().maxCoeff(), kTol * scale_of(tau));
    KDL::JntArray tau_kdl(static_cast<unsigned>(n));
    ASSERT_GE(
        id.CartToJnt(testing::to_kdl(q), testing::to_kdl(qd), testing::to_kdl(qdd), no_external, tau_kdl), 0);
    EXPECT_LT((data.tau - tau_kdl.data).cwiseAbs().maxCoeff(), kTol * scale_of(tau_kdl.data));
    const MatrixXd y = ref.regressor();
    EXPECT_LT((regressor(model, data, q, qd, qdd) - y).cwiseAbs().maxCoeff(), kTol * scale_of(y));
    EXPECT_LT((data.Y * zeta - tau).cwiseAbs().maxCoeff(), kTol * scale_of(tau));
    const VectorXd zero = VectorXd::Zero(n);
    const VectorXd g = Reference(model, q, zero, zero).rnea();
    EXPECT_LT((gravity_torque(model, data, q) - g).cwiseAbs().maxCoeff(), kTol * scale_of(g));
  }
}

TEST(DynamicsFastPaths, QuarterTurnPlacementsAgreeWithSpatialReferenceAndKdl) {
  std::mt19937 rng(17);
  const Model model = quarter_turn_chain(rng);
  expect_agreement_with_reference_and_kdl(model, rng);
  // The fast path was taken where it should be (and only there).
  using detail::FixedRotation;
  const std::vector<FixedRotation> expected = {FixedRotation::Identity,          FixedRotation::QuarterTurnX,
                                               FixedRotation::MinusQuarterTurnX, FixedRotation::QuarterTurnX,
                                               FixedRotation::MinusQuarterTurnX, FixedRotation::General,
                                               FixedRotation::General,           FixedRotation::General,
                                               FixedRotation::MinusQuarterTurnX, FixedRotation::QuarterTurnX};
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(static_cast<int>(detail::fixed_rotation(model.links[i], detail::joint_kind(model.links[i]))),
              static_cast<int>(expected[i]))
        << "link " << i;
}

TEST(DynamicsFastPaths, QuarterTurnPlacementsInATreeMatchTheMassMatrix) {
  // The 6-D reference above is for chains. On a tree, M from CRBA (which forms every placement and never
  // takes the signed-permutation path) gives an independent check: rnea(q, 0, e_i) - rnea(q, 0, 0) is
  // column i of M, and Y theta = rnea.
  std::mt19937 rng(18);
  Model tree = quarter_turn_chain(rng);
  tree.links[3].parent = 1;
  tree.links[7].parent = 1;
  tree.links[9].parent = 7;
  validate(tree, "quarter-turn tree");
  const auto n = static_cast<Eigen::Index>(tree.dof());
  Data data(tree);
  const VectorXd zeta = inertial_parameters(tree);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   qdd = random_vector(rng, n, 5.0);
    const MatrixXd m = inertia_matrix(tree, data, q);
    const VectorXd zero = VectorXd::Zero(n);
    const VectorXd bias = rnea(tree, data, q, zero, zero);
    for (Eigen::Index i = 0; i < n; ++i) {
      const VectorXd column = rnea(tree, data, q, zero, VectorXd::Unit(n, i)) - bias;
      EXPECT_LT((column - m.col(i)).cwiseAbs().maxCoeff(), kTol * scale_of(m));
    }
    const VectorXd tau = rnea(tree, data, q, qd, qdd);
    EXPECT_LT((regressor(tree, data, q, qd, qdd) * zeta - tau).cwiseAbs().maxCoeff(), kTol * scale_of(tau));
  }
}

// Chains of revolute-z joints placed by turns about the parent's x axis (DH twists) take the scalar
// x-turn recursion in rnea, gravity_torque and the regressor: random twists, exact and rounded quarter turns,
// the identity and the half turn, with zero and non-zero offsets.
// Rx(angle) with an exact x row and column, as a DH table or a URDF reader builds it (Eigen's AngleAxis
// rounds its diagonal entry c + (1 - c) and so need not give exactly 1).
Mat3 x_turn(double angle) {
  Mat3 r = Mat3::Identity();
  r(1, 1) = r(2, 2) = std::cos(angle);
  r(2, 1) = std::sin(angle);
  r(1, 2) = -std::sin(angle);
  return r;
}

Model x_turn_chain_model(std::mt19937& rng, std::size_t links, std::size_t fixed_parity = 0) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const double h = M_PI / 2;
  Mat3 exact_plus = Mat3::Zero();
  exact_plus(0, 0) = exact_plus(2, 1) = 1.0;
  exact_plus(1, 2) = -1.0;
  const std::vector<Mat3> fixed = {
      exact_plus, Mat3::Identity(),
      Eigen::Quaterniond(Eigen::AngleAxisd(-h, Vec3::UnitX())).toRotationMatrix(), x_turn(M_PI), x_turn(h)};
  Model model = random_chain(rng, std::vector<Kind>(links, Kind::RevoluteZ));
  for (std::size_t i = 0; i < links; ++i)
    model.links[i].placement.rotation =
        i % 2 == fixed_parity ? fixed[(i / 2) % fixed.size()] : x_turn(angle(rng));
  validate(model, "x-turn chain");
  return model;
}

TEST(DynamicsFastPaths, XTurnChainsAgreeWithSpatialReferenceAndKdl) {
  std::mt19937 rng(19);
  // The fixed rotations on the even links, then on the odd ones: the regressor starts each pair of rows
  // (j, j + 1) with a closed form of the carry through link j + 1, one per kind of rotation.
  for (std::size_t parity : {0, 1}) {
    for (std::size_t links : {1, 2, 7, 11}) {
      const Model model = x_turn_chain_model(rng, links, parity);
      ASSERT_TRUE(detail::x_turn_chain(model));
      expect_agreement_with_reference_and_kdl(model, rng);
    }
  }
}

TEST(DynamicsFastPaths, XTurnChainIsOnlyTakenWhereItApplies) {
  std::mt19937 rng(20);
  const Model model = x_turn_chain_model(rng, 5);
  EXPECT_TRUE(detail::x_turn_chain(model));
  Model negative_zero = model;  // -0 is zero
  negative_zero.links[2].placement.rotation(1, 0) = -0.0;
  negative_zero.links[3].axis.x() = -0.0;
  EXPECT_TRUE(detail::x_turn_chain(negative_zero));
  std::vector<Model> others(6, model);
  others[0].links[2].placement.rotation =
      Eigen::AngleAxisd(1e-9, Vec3::UnitY()) * others[0].links[2].placement.rotation;
  others[1].links[4].axis = Vec3::UnitX();
  others[2].links[0].axis = Vec3(1e-12, 0.0, 1.0).normalized();
  others[3].links[3].joint_type = JointType::Prismatic;
  others[4].links[3].parent = 1;  // a tree
  others[5].links[1].axis = -Vec3::UnitZ();
  for (std::size_t i = 0; i < others.size(); ++i) {
    validate(others[i], "variant");
    EXPECT_FALSE(detail::x_turn_chain(others[i])) << "variant " << i;
  }
}

TEST(DynamicsFastPaths, ResultsDoNotDependOnWhatDataHeldBefore) {
  // Data is scratch: a call must overwrite everything it returns, including the structurally zero blocks of
  // the regressors and the lower triangle of M.
  std::mt19937 rng(15);
  for (const Model& model : {test_chains().back(), x_turn_chain_model(rng, 7)}) {
    const auto n = static_cast<Eigen::Index>(model.dof());
    const VectorXd q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2.0),
                   qdd = random_vector(rng, n, 5.0);
    Data clean(model), dirty(model);
    dirty.Y.setConstant(7.0);
    dirty.Y_momentum.setConstant(7.0);
    dirty.Y_remainder.setConstant(7.0);
    dirty.M.setConstant(7.0);
    dirty.axis_scratch.setConstant(7.0);
    for (auto& f : dirty.force) f.setConstant(7.0);
    EXPECT_EQ(regressor(model, dirty, q, qd, qdd), regressor(model, clean, q, qd, qdd));
    EXPECT_EQ(inertia_matrix(model, dirty, q), inertia_matrix(model, clean, q));
    EXPECT_EQ(rnea(model, dirty, q, qd, qdd), rnea(model, clean, q, qd, qdd));
    momentum_regressors(model, dirty, q, qd);
    momentum_regressors(model, clean, q, qd);
    EXPECT_EQ(dirty.Y_momentum, clean.Y_momentum);
    EXPECT_EQ(dirty.Y_remainder, clean.Y_remainder);
  }
}

}  // namespace
}  // namespace ntvarm
