// Unit tests of the estimators on exact linear data and of the projection, selection and input checks.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "ntvarm/estimation/gradient_estimator.hpp"
#include "ntvarm/estimation/physical_consistency.hpp"
#include "ntvarm/estimation/recursive_least_squares.hpp"
#include "ntvarm/estimation/recursive_qr_estimator.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Random blocks of 2 rows for a 4-parameter problem, y = W theta exactly.
struct LinearData {
  std::vector<MatrixXd> rows;
  std::vector<VectorXd> targets;
};

LinearData linear_data(const VectorXd& theta, int blocks, unsigned seed, const MatrixXd& basis = MatrixXd()) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  LinearData d;
  for (int k = 0; k < blocks; ++k) {
    MatrixXd w(2, theta.size());
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = normal(rng);
    if (basis.size() > 0) w = w.leftCols(basis.cols()) * basis.transpose();  // rows restricted to span(basis)
    d.rows.push_back(w);
    d.targets.push_back(w * theta);
  }
  return d;
}

VectorXd theta4() { return (VectorXd(4) << 1.25, 5.0, 2.5, -0.3).finished(); }

TEST(RecursiveLeastSquares, MatchesBatchWeightedLeastSquares) {
  const VectorXd theta = theta4();
  const double lambda = 0.95;
  // Noisy targets so that forgetting matters; the batch solution of (7.64)-(7.66) is the reference.
  LinearData d = linear_data(theta, 200, 1);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (auto& y : d.targets)
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += noise(rng);
  const double delta = 1e-3;
  RecursiveLeastSquares rls(VectorXd::Zero(4), {lambda, delta});
  MatrixXd a = delta * MatrixXd::Identity(4, 4);
  VectorXd b = VectorXd::Zero(4);
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    rls.update(d.rows[k], d.targets[k]);
    a = lambda * a + d.rows[k].transpose() * d.rows[k];
    b = lambda * b + d.rows[k].transpose() * d.targets[k];
  }
  const VectorXd batch = a.ldlt().solve(b);
  // Both are backward-stable solutions of a system with condition ~ cond(A) (< 10 for Gaussian rows):
  // agreement to a few hundred ulps of |theta| per update is expected; 1e-12 is far above rounding.
  EXPECT_LT((rls.estimate() - batch).norm(), 1e-12 * theta.norm());
  EXPECT_LT((rls.information() - a).norm(), 1e-12 * a.norm());
  EXPECT_EQ(rls.rank(), 4);
  ASSERT_TRUE(rls.covariance().has_value());
  EXPECT_LT((*rls.covariance() * a - MatrixXd::Identity(4, 4)).norm(), 1e-10);
}

TEST(RecursiveQrEstimator, MatchesBatchHouseholderSolution) {
  const VectorXd theta = theta4();
  const double lambda = 0.9;
  LinearData d = linear_data(theta, 100, 3);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (auto& y : d.targets)
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += noise(rng);
  RecursiveQrEstimator qr(VectorXd::Zero(4), {lambda, QrSolution::KeepUnexcited});
  // Batch: stacked rows weighted lambda^((k-i)/2) (the thesis's X, Y of 7.64 with lambda_thesis = sqrt
  // lambda).
  const auto blocks = static_cast<Eigen::Index>(d.rows.size());
  MatrixXd x(2 * blocks, 4);
  VectorXd y(2 * blocks);
  for (Eigen::Index k = 0; k < blocks; ++k) {
    qr.update(d.rows[static_cast<std::size_t>(k)], d.targets[static_cast<std::size_t>(k)]);
    const double w = std::pow(lambda, 0.5 * static_cast<double>(blocks - 1 - k));
    x.middleRows(2 * k, 2) = w * d.rows[static_cast<std::size_t>(k)];
    y.segment(2 * k, 2) = w * d.targets[static_cast<std::size_t>(k)];
  }
  const VectorXd batch = x.householderQr().solve(y);
  EXPECT_LT((qr.estimate() - batch).norm(), 1e-12 * theta.norm());
  // |rho| is the minimal residual |V_2| of (7.68).
  EXPECT_NEAR(qr.least_squares_residual(), (y - x * batch).norm(), 1e-12 * y.norm());
  EXPECT_EQ(qr.rank(), 4);
}

TEST(RecursiveQrEstimator, RankDeficientDataKeepsUnexcitedDirections) {
  const VectorXd theta = theta4();
  // Rows confined to a 2-dimensional subspace: rank 2, two directions carry no information.
  MatrixXd basis = MatrixXd::Zero(4, 2);
  basis.col(0) << 1, 1, 0, 0;
  basis.col(1) << 0, 0, 1, -2;
  basis.col(0).normalize();
  basis.col(1).normalize();
  const LinearData d = linear_data(theta, 50, 5, basis);
  const VectorXd start = (VectorXd(4) << 0.3, -0.2, 0.1, 0.7).finished();
  RecursiveQrEstimator keep(start, {1.0, QrSolution::KeepUnexcited});
  RecursiveQrEstimator minimum(start, {1.0, QrSolution::MinimumNorm});
  RecursiveQrEstimator basic(start, {1.0, QrSolution::Basic});
  RecursiveLeastSquares rls(start, {1.0, 1e-6});
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    for (ParameterEstimator* e : std::initializer_list<ParameterEstimator*>{&keep, &minimum, &basic, &rls}) {
      e->update(d.rows[k], d.targets[k]);
    }
  }
  EXPECT_EQ(keep.rank(), 2);
  EXPECT_EQ(minimum.rank(), 2);
  EXPECT_EQ(basic.rank(), 2);
  EXPECT_EQ(rls.rank(), 2);  // from the data information, the prior excluded
  const MatrixXd excited = basis * basis.transpose();
  const MatrixXd unexcited = MatrixXd::Identity(4, 4) - excited;
  // All solutions fit the data: the excited part equals the truth's (exact data, rounding only).
  for (const ParameterEstimator* e :
       std::initializer_list<const ParameterEstimator*>{&keep, &minimum, &basic}) {
    EXPECT_LT((excited * (e->estimate() - theta)).norm(), 1e-10);
    EXPECT_LT(e->residual(), 1e-10);
  }
  EXPECT_LT((unexcited * (keep.estimate() - start)).norm(), 1e-10);  // unchanged where nothing was learnt
  EXPECT_LT((unexcited * minimum.estimate()).norm(), 1e-10);         // minimum norm: no unexcited component
  // Basic (7.69): the two non-pivot components are exactly zero.
  int zeros = 0;
  for (Eigen::Index i = 0; i < 4; ++i) zeros += basic.estimate()(i) == 0.0 ? 1 : 0;
  EXPECT_EQ(zeros, 2);
  // The RLS prior delta |theta - start|^2 pulls the unexcited directions to `start` as well.
  EXPECT_LT((unexcited * (rls.estimate() - start)).norm(), 1e-6);
  EXPECT_EQ(keep.condition(), std::numeric_limits<double>::infinity());
}

TEST(RecursiveLeastSquares, BoundedForgetting) {
  const VectorXd theta = theta4();
  // Rows in a 2-dimensional subspace, then nothing: exponential forgetting alone lets the information of the
  // unexcited directions decay like lambda^k (wind-up); the floor stops at a_min, the ceiling caps the
  // largest.
  MatrixXd basis = MatrixXd::Zero(4, 2);
  basis(0, 0) = basis(2, 1) = 1.0;
  const LinearData d = linear_data(theta, 3000, 12, basis);
  const double lambda = 0.99;
  RecursiveLeastSquares plain(VectorXd::Zero(4), {lambda, 1.0});
  RecursiveLeastSquares bounded(VectorXd::Zero(4), {lambda, 1.0, 0.5, 20.0});
  RecursiveLeastSquaresOptions directional_options{lambda, 1.0};
  directional_options.mode = Forgetting::Directional;
  RecursiveLeastSquares directional(VectorXd::Zero(4), directional_options);
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    for (RecursiveLeastSquares* e : {&plain, &bounded, &directional}) e->update(d.rows[k], d.targets[k]);
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(bounded.information(), Eigen::EigenvaluesOnly);
    ASSERT_LE(eig.eigenvalues().maxCoeff(), 20.0 * (1.0 + 1e-12));
    ASSERT_GE(eig.eigenvalues().minCoeff(), 0.5 * (1.0 - 1e-12));
  }
  // Unexcited coordinates 1 and 3: plain decays to lambda^3000 = 8e-14 of the prior, the floor holds 0.5,
  // directional forgetting keeps the prior's 1.
  EXPECT_LT(plain.information()(1, 1), 1e-12);
  EXPECT_NEAR(bounded.information()(1, 1), 0.5, 1e-6);
  EXPECT_NEAR(directional.information()(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(directional.information()(3, 3), 1.0, 1e-12);
  // Excited coordinates: stationary information E[w^2] / (1 - lambda) = 2 / 0.01 = 200 per coordinate for
  // both forgetting rules (sampling spread over a 100-sample memory: +-30 %).
  EXPECT_NEAR(plain.information()(0, 0), 200.0, 60.0);
  EXPECT_NEAR(directional.information()(0, 0), 200.0, 60.0);
  // All fit the excited part exactly.
  for (RecursiveLeastSquares* e : {&plain, &bounded, &directional}) {
    EXPECT_NEAR(e->estimate()(0), theta(0), 1e-9);
    EXPECT_NEAR(e->estimate()(2), theta(2), 1e-9);
  }
  RecursiveLeastSquaresOptions invalid = directional_options;
  invalid.information_floor = 1.0;
  EXPECT_THROW(RecursiveLeastSquares(VectorXd::Zero(4), invalid), std::invalid_argument);
}

TEST(GradientEstimator, ConvergesOnExactData) {
  const VectorXd theta = theta4();
  const LinearData d = linear_data(theta, 4000, 6);
  // Rows are standard normal: E[W^T W] = 2 I per block. The mean error then obeys e <- (I - 2 g dt) e, so
  // after N blocks |e_N| ~ exp(-2 g dt N) |e_0| = exp(-16) with g dt = 0.002, N = 4000. Fluctuations of W^T W
  // around its mean slow the slowest direction; a factor 1e4 margin gives the bound 1e-3 * |e_0| (still
  // decisive: without convergence the error would stay at |e_0|).
  GradientEstimator gradient(VectorXd::Zero(4), {2.0, 1e-3, 0.0});
  double previous = theta.norm();
  bool monotone = true;
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    gradient.update(d.rows[k], d.targets[k]);
    const double now = (gradient.estimate() - theta).norm();
    monotone = monotone && now <= previous * (1.0 + 1e-12);  // (7.61): L never increases on exact data
    previous = now;
  }
  EXPECT_TRUE(monotone);
  EXPECT_LT((gradient.estimate() - theta).norm(), 1e-3 * theta.norm());
  EXPECT_FALSE(gradient.covariance().has_value());
}

TEST(Estimators, RejectBadInputWithoutChangingState) {
  RecursiveLeastSquares rls(VectorXd::Zero(4), {0.99, 1e-6});
  RecursiveQrEstimator qr(VectorXd::Zero(4), {0.99});
  GradientEstimator gradient(VectorXd::Zero(4), {1.0, 1e-3});
  const LinearData d = linear_data(theta4(), 5, 7);
  for (ParameterEstimator* e : std::initializer_list<ParameterEstimator*>{&rls, &qr, &gradient}) {
    for (std::size_t k = 0; k < d.rows.size(); ++k) e->update(d.rows[k], d.targets[k]);
    const VectorXd before = e->estimate();
    const MatrixXd info = e->data_information();
    MatrixXd nan_rows = d.rows[0];
    nan_rows(1, 2) = std::nan("");
    VectorXd inf_targets = d.targets[0];
    inf_targets(0) = std::numeric_limits<double>::infinity();
    EXPECT_THROW(e->update(nan_rows, d.targets[0]), std::invalid_argument);
    EXPECT_THROW(e->update(d.rows[0], inf_targets), std::invalid_argument);
    EXPECT_THROW(e->update(MatrixXd::Zero(2, 3), VectorXd::Zero(2)), std::invalid_argument);
    EXPECT_THROW(e->update(MatrixXd::Zero(2, 4), VectorXd::Zero(3)), std::invalid_argument);
    EXPECT_THROW(e->set_estimate(VectorXd::Zero(5)), std::invalid_argument);
    EXPECT_THROW(e->set_estimate(VectorXd::Constant(4, std::nan(""))), std::invalid_argument);
    EXPECT_EQ(e->estimate(), before);
    EXPECT_EQ(e->data_information(), info);
    e->update(MatrixXd::Zero(0, 4), VectorXd::Zero(0));  // empty block: nothing happens
    EXPECT_EQ(e->estimate(), before);
    e->reset();
    EXPECT_EQ(e->estimate(), VectorXd::Zero(4));
    EXPECT_EQ(e->updates(), 0u);
  }
  EXPECT_THROW(RecursiveLeastSquares(VectorXd::Zero(4), {1.5, 1e-6}), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(VectorXd::Zero(4), {0.99, 0.0}), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(VectorXd::Zero(4), {0.99, 1e-6, 2.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(RecursiveQrEstimator(VectorXd::Zero(4), {0.0}), std::invalid_argument);
  EXPECT_THROW(GradientEstimator(VectorXd::Zero(4), {-1.0, 1e-3}), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(VectorXd::Constant(4, NAN), {}), std::invalid_argument);
  EXPECT_THROW(rls.set_projection(PhysicalConsistencyProjection(ParameterSelection::all(1))),
               std::invalid_argument);
}

TEST(ParameterSelection, PlanarAllAndExplicit) {
  const ParameterSelection planar = ParameterSelection::planar(2);
  EXPECT_EQ(planar.columns(), (std::vector<int>{9, 0, 1, 2, 19, 10, 11, 12}));
  EXPECT_EQ(planar.unselected().size(), 12u);
  const VectorXd full = VectorXd::LinSpaced(20, 0.0, 19.0);
  EXPECT_EQ(planar.select(full), (VectorXd(8) << 9, 0, 1, 2, 19, 10, 11, 12).finished());
  EXPECT_EQ(planar.insert(planar.select(full), VectorXd::Zero(20)).sum(), 9 + 0 + 1 + 2 + 19 + 10 + 11 + 12);
  EXPECT_EQ(ParameterSelection::all(1).size(), 10);
  EXPECT_THROW(ParameterSelection::from_columns({1, 1}, 1), std::invalid_argument);
  EXPECT_THROW(ParameterSelection::from_columns({10}, 1), std::invalid_argument);
  EXPECT_THROW(ParameterSelection::from_columns({}, 1), std::invalid_argument);
  EXPECT_THROW(ParameterSelection::planar(0), std::invalid_argument);
  EXPECT_THROW(planar.select(VectorXd::Zero(10)), std::invalid_argument);
  EXPECT_THROW(planar.select_columns(MatrixXd::Zero(2, 10)), std::invalid_argument);
}

TEST(PhysicalConsistency, PlanarProjectionIsTheNearestConsistentPoint) {
  const PhysicalConsistencyProjection projection(ParameterSelection::planar(1), 0.0);
  // Consistent points are left alone (the point mass of the thesis's arm lies on the boundary).
  const VectorXd point_mass = (VectorXd(4) << 1.25, 5.0, 2.5, 0.0).finished();
  EXPECT_TRUE(projection.is_consistent(point_mass));
  EXPECT_LT((projection.project(point_mass) - point_mass).norm(), 1e-13);
  // Inconsistent estimates: negative mass, inertia below |h|^2 / m.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  // The projection is nearest in the metric Izz^2 + m^2 + 2|h|^2 (see the header): check against random
  // consistent points built as Izz = |h|^2/m + s, m > 0, s >= 0.
  auto metric = [](const VectorXd& a) {
    return std::sqrt(a(0) * a(0) + a(1) * a(1) + 2.0 * a.tail(2).squaredNorm());
  };
  int inconsistent = 0;
  for (int trial = 0; trial < 200; ++trial) {
    VectorXd x(4);
    for (int i = 0; i < 4; ++i) x(i) = u(rng);
    const VectorXd p = projection.project(x);
    ASSERT_TRUE(projection.is_consistent(p));
    EXPECT_LT((projection.project(p) - p).norm(), 1e-12 * (1.0 + p.norm()));  // idempotent
    if (projection.is_consistent(x)) continue;
    ++inconsistent;
    const double distance = metric(x - p);
    for (int c = 0; c < 200; ++c) {
      VectorXd y(4);
      y(1) = std::abs(u(rng)) + 1e-3;
      y(2) = u(rng);
      y(3) = u(rng);
      y(0) = y.tail(2).squaredNorm() / y(1) + std::abs(u(rng));
      EXPECT_GE(metric(x - y), distance * (1.0 - 1e-12));
    }
  }
  EXPECT_GT(inconsistent, 50);
  // With a floor, the mass becomes strictly positive and the inertia about the centre of mass positive.
  const PhysicalConsistencyProjection floored(ParameterSelection::planar(1), 1e-3);
  const VectorXd bad = (VectorXd(4) << 0.1, -2.0, 1.0, 0.5).finished();
  const VectorXd fixed = floored.project(bad);
  EXPECT_GT(fixed(1), 0.0);
  EXPECT_GT(fixed(0) - fixed.tail(2).squaredNorm() / fixed(1), 0.0);
  EXPECT_GE(floored.consistency_margin(fixed), 1e-3 * (1.0 - 1e-9));
}

TEST(PhysicalConsistency, FullProjectionGivesPositiveMassAndInertiaAboutCentreOfMass) {
  const ParameterSelection all = ParameterSelection::all(1);
  const PhysicalConsistencyProjection projection(all, 1e-6);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix<double, 10, 1> x;
    for (int i = 0; i < 10; ++i) x(i) = u(rng);
    const VectorXd p = projection.project(x);
    ASSERT_TRUE(projection.is_consistent(p));
    const RigidBodyInertia body = inertia_from_parameters(p);
    EXPECT_GT(body.mass, 0.0);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(body.inertia_com);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // Triangle inequality of the principal moments (implied by a positive pseudo-inertia).
    const Eigen::Vector3d d = eig.eigenvalues();
    EXPECT_LE(d(2), d(0) + d(1) + 1e-9);
  }
  // A physical body is left unchanged.
  RigidBodyInertia rod;
  rod.mass = 2.0;
  rod.com = Vec3(0.3, 0.1, -0.05);
  rod.inertia_com = Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal();
  const VectorXd theta = inertial_parameters(rod);
  EXPECT_LT((projection.project(theta) - theta).norm(), 1e-12 * theta.norm());
  // Partial selections the projection cannot handle are refused at construction.
  EXPECT_THROW(PhysicalConsistencyProjection(ParameterSelection::from_columns({0, 1}, 1)),
               std::invalid_argument);
  EXPECT_THROW(PhysicalConsistencyProjection(all, -1.0), std::invalid_argument);
  EXPECT_THROW(projection.project(VectorXd::Zero(4)), std::invalid_argument);
}

TEST(PhysicalConsistency, ProjectedEstimatorStaysConsistent) {
  // Data that pull the unprojected estimate to a negative mass: y = W theta_bad with theta_bad inconsistent.
  const VectorXd bad = (VectorXd(4) << 0.1, -1.0, 0.5, 0.0).finished();
  const LinearData d = linear_data(bad, 100, 10);
  RecursiveLeastSquares plain(VectorXd::Zero(4), {0.99, 1e-6});
  RecursiveLeastSquares projected(VectorXd::Zero(4), {0.99, 1e-6});
  projected.set_projection(PhysicalConsistencyProjection(ParameterSelection::planar(1), 1e-6));
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    plain.update(d.rows[k], d.targets[k]);
    projected.update(d.rows[k], d.targets[k]);
    ASSERT_TRUE(projected.projection()->is_consistent(projected.estimate())) << "update " << k;
  }
  EXPECT_LT(plain.estimate()(1), 0.0);  // what the projection prevents
  EXPECT_GT(projected.estimate()(1), 0.0);
}

}  // namespace
}  // namespace ntvarm
