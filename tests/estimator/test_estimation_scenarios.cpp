// The estimators on data of the thesis's two-link arm (Appendix A): recovery of zeta = [Izz, m, mcx, mcy] of
// link 2 (Section 7.5), rank detection, behaviour without excitation, payload change and the self-tuning
// pipeline. Recovery, the gradient law and the no-excitation case run on RK4 of the project's dynamics (their
// 1e-6 bounds need O(dt^2) data); recovery again, rank, payload change and decimation on Bullet's arm.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "arm_data.hpp"
#include "bullet_data.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/estimation/gradient_estimator.hpp"
#include "ntvarm/estimation/recursive_least_squares.hpp"
#include "ntvarm/estimation/recursive_qr_estimator.hpp"
#include "ntvarm/estimation/self_tuning_estimator.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test::Sample;

constexpr double kDt = 1e-3;
constexpr double kSigma = 10.0;

SelfTuningEstimatorOptions pipeline_options(int decimation = 1) {
  SelfTuningEstimatorOptions o;
  o.filter = {kSigma, kDt, {1}};
  o.decimation = decimation;
  return o;
}

// Feeds samples through a pipeline; records the identity error E = y - W zeta_true of every row (exact data
// still carry the O(dt^2) discretization error of the filtered regressor) and the data information.
struct FeedResult {
  double identity_error_norm = 0.0;  // |E| over all rows
  double lambda_min = 0.0;           // smallest eigenvalue of sum W^T W
};

FeedResult feed(SelfTuningEstimator& pipeline, const std::vector<Sample>& samples,
                const VectorXd& zeta_true) {
  const Model model = builtin_robot("thesis2link");
  FilteredRegressor reference(model, pipeline_options().filter);
  double e2 = 0.0;
  MatrixXd info = MatrixXd::Zero(4, 4);
  for (const Sample& s : samples) {
    pipeline.add_sample(s.q, s.qd, s.tau);
    reference.update(s.q, s.qd, s.tau);
    const MatrixXd w = ParameterSelection::planar(1).select_columns(reference.regressor());
    e2 += (reference.target() - w * zeta_true).squaredNorm();
    info += w.transpose() * w;
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(info, Eigen::EigenvaluesOnly);
  return {std::sqrt(e2), eig.eigenvalues().minCoeff()};
}

std::vector<Sample> exciting_run(const Model& plant, double duration) {
  return test::simulate(plant, test::exciting_torque, duration, kDt, VectorXd::Zero(2), VectorXd::Zero(2));
}

// Bullet's steps per 1 ms sample for the data of the rank, payload and decimation tests: its semi-implicit
// Euler leaves the filtered identity an error O(dt / substeps), which the bounds of those tests take as
// measured (the least-squares perturbation bound).
constexpr int kSubsteps = 10;

std::vector<Sample> bullet_exciting_run(const Model& plant, double duration,
                                        const test::MassChange& change = {}) {
  return test::simulate_bullet(plant, test::exciting_torque, duration, kDt, VectorXd::Zero(2),
                               VectorXd::Zero(2), kSubsteps, change);
}

TEST(ArmEstimation, LeastSquaresAndQrRecoverZeta) {
  const Model model = builtin_robot("thesis2link");
  const VectorXd zeta = test::planar_zeta(model);  // [m l2^2, m, m l2, 0] = [1.25, 5, 2.5, 0]
  const auto samples = exciting_run(model, 10.0);
  const double delta = 1e-6;
  SelfTuningEstimator rls(
      model, pipeline_options(), ParameterSelection::planar(1),
      std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), RecursiveLeastSquaresOptions{1.0, delta}));
  SelfTuningEstimator qr(model, pipeline_options(), ParameterSelection::planar(1),
                         std::make_unique<RecursiveQrEstimator>(VectorXd::Zero(4), RecursiveQrOptions{1.0}));
  const FeedResult data = feed(rls, samples, zeta);
  feed(qr, samples, zeta);
  // Least-squares perturbation: the solution differs from zeta by X^+ E, so |error| <= |E| / sigma_min(X);
  // the RLS prior adds at most delta |zeta| / lambda_min.
  const double bound =
      data.identity_error_norm / std::sqrt(data.lambda_min) + delta * zeta.norm() / data.lambda_min;
  const double rls_error = (rls.estimate() - zeta).norm() / zeta.norm();
  const double qr_error = (qr.estimate() - zeta).norm() / zeta.norm();
  std::printf("[measured] identity |E| = %.3e, lambda_min(X^T X) = %.3e, bound = %.3e (relative %.3e)\n",
              data.identity_error_norm, data.lambda_min, bound, bound / zeta.norm());
  std::printf("[measured] relative error RLS %.3e, QR %.3e; cond %.3e; rank RLS %d QR %d\n", rls_error,
              qr_error, rls.estimator().condition(), rls.estimator().rank(), qr.estimator().rank());
  EXPECT_LT(rls_error, 1e-6);
  EXPECT_LT(qr_error, 1e-6);
  EXPECT_LT(rls_error * zeta.norm(), bound);
  EXPECT_LT(qr_error * zeta.norm(), bound);
  EXPECT_EQ(rls.estimator().rank(), 4);
  EXPECT_EQ(qr.estimator().rank(), 4);
  // The controller's full vector: link 1 from the model, link 2 from the estimate.
  const VectorXd full = rls.parameters();
  EXPECT_EQ(full.head(10), inertial_parameters(model).head(10));
  EXPECT_LT((full.segment(10, 10) - inertial_parameters(model).segment(10, 10)).norm(), 1e-6 * zeta.norm());
}

// The same recovery on data the project's dynamics did not make: Bullet's arm under the same torque law.
// Its semi-implicit Euler step leaves the filtered identity an O(dt) error rather than O(dt^2), which the
// least-squares perturbation bound takes as measured (|E| over the rows, against the true zeta): any
// estimate further from zeta than that bound is the estimator's error, not the data's. And the data are
// good enough for the claim of 7.5 that the node tests hold on the Bullet plant: zeta within 1 %.
TEST(ArmEstimation, LeastSquaresAndQrRecoverZetaFromBulletData) {
  const Model model = builtin_robot("thesis2link");
  const VectorXd zeta = test::planar_zeta(model);
  const auto samples =
      test::simulate_bullet(model, test::exciting_torque, 10.0, kDt, VectorXd::Zero(2), VectorXd::Zero(2));
  const double delta = 1e-6;
  SelfTuningEstimator rls(
      model, pipeline_options(), ParameterSelection::planar(1),
      std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), RecursiveLeastSquaresOptions{1.0, delta}));
  SelfTuningEstimator qr(model, pipeline_options(), ParameterSelection::planar(1),
                         std::make_unique<RecursiveQrEstimator>(VectorXd::Zero(4), RecursiveQrOptions{1.0}));
  const FeedResult data = feed(rls, samples, zeta);
  feed(qr, samples, zeta);
  const double bound =
      data.identity_error_norm / std::sqrt(data.lambda_min) + delta * zeta.norm() / data.lambda_min;
  const double rls_error = (rls.estimate() - zeta).norm(), qr_error = (qr.estimate() - zeta).norm();
  std::printf(
      "[measured] Bullet data: identity |E| = %.3e, bound = %.3e; error RLS %.3e, QR %.3e (relative "
      "%.3e, %.3e)\n",
      data.identity_error_norm, bound, rls_error, qr_error, rls_error / zeta.norm(), qr_error / zeta.norm());
  EXPECT_LT(rls_error, bound);
  EXPECT_LT(qr_error, bound);
  EXPECT_LT(rls_error, 0.01 * zeta.norm());
  EXPECT_LT(qr_error, 0.01 * zeta.norm());
  EXPECT_EQ(rls.estimator().rank(), 4);
  EXPECT_EQ(qr.estimator().rank(), 4);
}

TEST(ArmEstimation, GradientLawConverges) {
  const Model model = builtin_robot("thesis2link");
  const VectorXd zeta = test::planar_zeta(model);
  const auto samples = exciting_run(model, 20.0);
  // Gain from the excitation: the averaged error dynamics of (7.60) are e' = -Gamma Rbar e with
  // Rbar = dt/T sum W^T W, so |e(T)| <= exp(-Gamma dt lambda_min(sum W^T W)) |e(0)| when averaging holds.
  // First pass: measure the excitation; discrete stability needs Gamma dt lambda_max(W_k^T W_k) < 2.
  FilteredRegressor probe(model, pipeline_options().filter);
  MatrixXd info = MatrixXd::Zero(4, 4);
  double largest_row_block = 0.0;
  for (const Sample& s : samples) {
    probe.update(s.q, s.qd, s.tau);
    const MatrixXd w = ParameterSelection::planar(1).select_columns(probe.regressor());
    info += w.transpose() * w;
    largest_row_block = std::max(largest_row_block, w.squaredNorm());
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(info, Eigen::EigenvaluesOnly);
  const double lambda_min = eig.eigenvalues().minCoeff();
  const double target_exponent = 12.0;  // aim: exp(-12) = 6e-6 from the averaged dynamics
  const double gain = target_exponent / (kDt * lambda_min);
  std::printf("[measured] gradient: lambda_min %.3e, max |W_k|^2 %.3e, gain %.3e, stability figure %.3e\n",
              lambda_min, largest_row_block, gain, gain * kDt * largest_row_block);
  ASSERT_LT(gain * kDt * largest_row_block, 2.0) << "the thesis's law would be unstable at this gain";
  SelfTuningEstimator gradient(
      model, pipeline_options(), ParameterSelection::planar(1),
      std::make_unique<GradientEstimator>(VectorXd::Zero(4), GradientEstimatorOptions{gain, kDt}));
  double max_increase = 0.0, previous = zeta.norm();
  for (const Sample& s : samples) {
    gradient.add_sample(s.q, s.qd, s.tau);
    const double now = (gradient.estimate() - zeta).norm();
    max_increase = std::max(max_increase, now - previous);
    previous = now;
  }
  const double error = (gradient.estimate() - zeta).norm() / zeta.norm();
  std::printf("[measured] gradient relative error after 20 s %.3e, largest step increase of |error| %.3e\n",
              error, max_increase);
  // The averaged rate is not exact for a time-varying W (the slowest direction rotates): allow half the
  // exponent, exp(-6) = 2.5e-3. The O(dt^2) identity error only adds a bias of the order of the LS bound
  // (1e-7).
  EXPECT_LT(error, std::exp(-0.5 * target_exponent));
  // (7.61): L is non-increasing up to the identity error, whose effect per step is ~ gain dt |W||E| << 1e-6.
  EXPECT_LT(max_increase, 1e-6);
}

TEST(ArmEstimation, RankReflectsExcitation) {
  const ParameterSelection planar = ParameterSelection::planar(1);
  // (a) At rest under gravity at a fixed pose: W rows are [0, g l1 c1/sigma, g c12/sigma, -g s12/sigma] and
  // [0, 0, g c12/sigma, -g s12/sigma] (7.83): rank 2 (m, and one combination of mcx, mcy).
  {
    const Model model = builtin_robot("thesis2link");
    const VectorXd q = (VectorXd(2) << 0.4, -0.7).finished();
    const VectorXd qd = VectorXd::Zero(2);
    // The holding torque from Appendix A's G(q) (point masses m1 = 10, m2 = 5 kg at l1 = 0.7, l2 = 0.5 m,
    // g = 9.8), not from the project's dynamics.
    const double g = 9.8, cos1 = std::cos(q(0)), cos12 = std::cos(q(0) + q(1));
    const VectorXd hold =
        (VectorXd(2) << g * (15.0 * 0.7 * cos1 + 5.0 * 0.5 * cos12), g * 5.0 * 0.5 * cos12).finished();
    SelfTuningEstimator rls(
        model, pipeline_options(), planar,
        std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), RecursiveLeastSquaresOptions{}));
    SelfTuningEstimator qr(model, pipeline_options(), planar,
                           std::make_unique<RecursiveQrEstimator>(VectorXd::Zero(4), RecursiveQrOptions{}));
    for (int k = 0; k < 3000; ++k) {
      rls.add_sample(q, qd, hold);
      qr.add_sample(q, qd, hold);
    }
    EXPECT_EQ(rls.estimator().rank(), 2);
    EXPECT_EQ(qr.estimator().rank(), 2);
    // The excited combinations are right: the gravity torque it predicts equals the true one.
    const VectorXd zeta = test::planar_zeta(model);
    std::printf("[measured] at rest: m off by %.3e, mcx c12 - mcy s12 off by %.3e, cond %.3e\n",
                qr.estimate()(1) - zeta(1),
                qr.estimate()(2) * std::cos(q(0) + q(1)) - qr.estimate()(3) * std::sin(q(0) + q(1)) -
                    (zeta(2) * std::cos(q(0) + q(1)) - zeta(3) * std::sin(q(0) + q(1))),
                qr.estimator().condition());
    // Data at rest satisfy the filtered identity exactly (both sides are the same filter of constants), so
    // only round-off remains: about eps |zeta| per update, summed over the 3000 updates.
    const double round_off = 3000.0 * std::numeric_limits<double>::epsilon() * zeta.norm();
    EXPECT_NEAR(qr.estimate()(1), zeta(1), round_off);  // m
    const double c12 = std::cos(q(0) + q(1)), s12 = std::sin(q(0) + q(1));
    EXPECT_NEAR(qr.estimate()(2) * c12 - qr.estimate()(3) * s12, zeta(2) * c12 - zeta(3) * s12, round_off);
  }
  // (b) Horizontal arm (g = 0) with link 2 locked relative to link 1 (q2 held by computed torque): joint 1
  // sees only Izz + l1^2 m + 2 l1 mcx' and joint 2 Izz + l1 mcx' (inertial) and mcy' (centrifugal), where '
  // is the locked direction: rank 3.
  {
    const Model model = thesis_two_link(0.7, 0.5, 10.0, 5.0, 0.0);
    const double locked = 0.6;
    auto lock = [locked](const Model& m, double t, const VectorXd& q, const VectorXd& qd) {
      Data data(m);
      VectorXd qdd(2);
      const double r = 0.8 * std::sin(1.3 * t) + 0.4 * std::sin(3.1 * t);
      const double rd = 1.04 * std::cos(1.3 * t) + 1.24 * std::cos(3.1 * t);
      const double rdd = -1.352 * std::sin(1.3 * t) - 3.844 * std::sin(3.1 * t);
      qdd << rdd + 400.0 * (r - q(0)) + 40.0 * (rd - qd(0)), 1e4 * (locked - q(1)) - 200.0 * qd(1);
      return VectorXd(rnea(m, data, q, qd, qdd));
    };
    const VectorXd q0 = (VectorXd(2) << 0.0, locked).finished();
    const auto samples = test::simulate_bullet(model, lock, 6.0, kDt, q0, VectorXd::Zero(2), kSubsteps);
    double drift = 0.0;
    for (const Sample& s : samples) drift = std::max(drift, std::abs(s.q(1) - locked));
    SelfTuningEstimator qr(model, pipeline_options(), planar,
                           std::make_unique<RecursiveQrEstimator>(VectorXd::Zero(4), RecursiveQrOptions{}));
    SelfTuningEstimator rls(
        model, pipeline_options(), planar,
        std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), RecursiveLeastSquaresOptions{}));
    for (const Sample& s : samples) {
      qr.add_sample(s.q, s.qd, s.tau);
      rls.add_sample(s.q, s.qd, s.tau);
    }
    std::printf("[measured] locked elbow: max |q2 - locked| %.3e rad, rank QR %d RLS %d\n", drift,
                qr.estimator().rank(), rls.estimator().rank());
    EXPECT_EQ(qr.estimator().rank(), 3);
    EXPECT_EQ(rls.estimator().rank(), 3);
  }
  // (c) All 10 parameters of link 2 on the planar arm under exciting motion: only the planar four are seen.
  {
    const Model model = builtin_robot("thesis2link");
    const VectorXd zeta = test::planar_zeta(model);
    const VectorXd start = VectorXd::Constant(10, 0.1);
    auto excited = [](const VectorXd& p) { return (VectorXd(4) << p(9), p(0), p(1), p(2)).finished(); };
    SelfTuningEstimator qr(model, pipeline_options(), ParameterSelection::all(1),
                           std::make_unique<RecursiveQrEstimator>(start, RecursiveQrOptions{}));
    SelfTuningEstimator qr_fine(model, pipeline_options(), ParameterSelection::all(1),
                                std::make_unique<RecursiveQrEstimator>(start, RecursiveQrOptions{}));
    // The planar four [Izz, m, mcx, mcy] are the excited ones. Two checks: the least-squares perturbation
    // bound of the data's identity error in their columns, |error| <= |E| / sigma_min(X); and, with an
    // oracle that shares nothing with the regressor, first-order convergence to the zeta Bullet was given
    // as its step is halved (as in PayloadChangeReconverges).
    const FeedResult data = feed(qr, bullet_exciting_run(model, 6.0), zeta);
    for (const Sample& s : test::simulate_bullet(model, test::exciting_torque, 6.0, kDt, VectorXd::Zero(2),
                                                 VectorXd::Zero(2), 2 * kSubsteps))
      qr_fine.add_sample(s.q, s.qd, s.tau);
    const double bound = data.identity_error_norm / std::sqrt(data.lambda_min);
    const double error = (excited(qr.estimate()) - zeta).norm();
    const double fine_error = (excited(qr_fine.estimate()) - zeta).norm();
    const double step_change = (excited(qr.estimate()) - excited(qr_fine.estimate())).norm();
    std::printf(
        "[measured] all 10 parameters, Bullet data: error of the excited four %.3e, bound %.3e; halved step: "
        "error %.3e, change %.3e\n",
        error, bound, fine_error, step_change);
    EXPECT_EQ(qr.estimator().rank(), 4);
    EXPECT_EQ(qr_fine.estimator().rank(), 4);
    EXPECT_LT(error, bound);
    EXPECT_LT(fine_error, 2.0 * step_change);
    const VectorXd truth = inertial_parameters(model).segment(10, 10);
    for (int c : {3, 4, 5, 6, 7, 8})
      EXPECT_NEAR(qr.estimate()(c), 0.1, 1e-12) << "unexcited parameter " << c << " moved";
  }
}

// 5 s of exciting motion, then the arm brought to rest at a pose and held there for 60 s; the estimator sees
// q and qd with uniform noise (+-1e-3 rad, +-1e-2 rad/s).
std::vector<Sample> excite_then_rest(const Model& model) {
  const VectorXd pose = (VectorXd(2) << 0.3, 0.5).finished();
  auto law = [pose](const Model& m, double t, const VectorXd& q, const VectorXd& qd) {
    if (t < 5.0) return test::exciting_torque(m, t, q, qd);
    Data data(m);
    VectorXd tau = gravity_torque(m, data, q);
    tau += 200.0 * (pose - q) - 30.0 * qd;
    return tau;
  };
  return test::with_noise(test::simulate(model, law, 65.0, kDt, VectorXd::Zero(2), VectorXd::Zero(2)), 1e-3,
                          1e-2, 11);
}

struct RestRun {
  double error_at_5s = 0.0;     // relative |zeta_hat - zeta| when the excitation stops
  double max_error_rest = 0.0;  // max over the 60 s at rest
  double final_error = 0.0;
  double min_information = 0.0;  // smallest eigenvalue of the gain's information at the end (RLS)
};

RestRun run_rest(const std::vector<Sample>& samples, std::unique_ptr<ParameterEstimator> estimator) {
  const Model model = builtin_robot("thesis2link");
  const VectorXd zeta = test::planar_zeta(model);
  SelfTuningEstimator pipeline(model, pipeline_options(), ParameterSelection::planar(1),
                               std::move(estimator));
  RestRun run;
  for (const Sample& s : samples) {
    pipeline.add_sample(s.q, s.qd, s.tau);
    const double e = (pipeline.estimate() - zeta).norm() / zeta.norm();
    if (std::abs(s.t - 5.0) < 0.5 * kDt) run.error_at_5s = e;
    if (s.t > 5.0) run.max_error_rest = std::max(run.max_error_rest, e);
    run.final_error = e;
  }
  if (const auto* rls = dynamic_cast<const RecursiveLeastSquares*>(&pipeline.estimator())) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(rls->information(), Eigen::EigenvaluesOnly);
    run.min_information = eig.eigenvalues().minCoeff();
  }
  return run;
}

TEST(ArmEstimation, BoundedWithoutExcitation) {
  const Model model = builtin_robot("thesis2link");
  const auto samples = excite_then_rest(model);
  const double lambda = 0.999;  // a 1 s memory at 1 kHz
  // At rest only m and one combination of mcx, mcy are excited (rank 2); the other two directions see noise
  // only, and plain least squares there converges to an errors-in-variables answer (the noise of F_*, through
  // link 1's inertia, correlates with the noise of W): the thesis's estimator drifts by several times |zeta|.
  // Directional forgetting keeps the information A_kept of the exciting phase in those directions; noise adds
  // N e (N updates, e per update), so the estimate moves at most the fraction N e / (A_kept + N e) of the way
  // towards the plain estimator's answer: that is the derived bound below. Design goal: under 5 % of |zeta|.
  RecursiveLeastSquaresOptions plain{lambda, 1e-6};
  RecursiveLeastSquaresOptions floored{lambda, 1e-6, 1.0};
  // Excitation threshold: calibrated, as one would on a robot, on a separate noise-only record (arm held at
  // another pose for 5 s, other noise seed): the directions gravity does not excite show what noise alone
  // gives over one memory length; the threshold is 10 times that.
  const VectorXd other_pose = (VectorXd(2) << -0.4, 1.0).finished();
  auto hold = [other_pose](const Model& m, double, const VectorXd& q, const VectorXd& qd) {
    Data data(m);
    VectorXd tau = gravity_torque(m, data, q);
    tau += 200.0 * (other_pose - q) - 30.0 * qd;
    return tau;
  };
  const auto quiet =
      test::with_noise(test::simulate(model, hold, 5.0, kDt, other_pose, VectorXd::Zero(2)), 1e-3, 1e-2, 99);
  RecursiveLeastSquaresOptions directional{lambda, 1e-6};
  directional.mode = Forgetting::Directional;
  double noise_per_update = 0.0;
  {
    SelfTuningEstimator pipeline(model, pipeline_options(), ParameterSelection::planar(1),
                                 std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), directional));
    for (const Sample& s : quiet) pipeline.add_sample(s.q, s.qd, s.tau);
    const auto& rls = dynamic_cast<const RecursiveLeastSquares&>(pipeline.estimator());
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(rls.excitation(), Eigen::EigenvaluesOnly);
    // Ascending: the two smallest are the directions only noise excites at rest (rank 2, test above).
    directional.excitation_threshold = 10.0 * eig.eigenvalues()(1);
    noise_per_update = (1.0 - directional.excitation_forgetting) * eig.eigenvalues()(1);
    std::printf(
        "[measured] noise-only excitation eigenvalues %.3e %.3e (gravity %.3e %.3e): threshold %.3e\n",
        eig.eigenvalues()(0), eig.eigenvalues()(1), eig.eigenvalues()(2), eig.eigenvalues()(3),
        directional.excitation_threshold);
  }
  const RestRun r_plain =
      run_rest(samples, std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), plain));
  const RestRun r_floor =
      run_rest(samples, std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), floored));
  const RestRun r_dir =
      run_rest(samples, std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), directional));
  const RestRun r_qr = run_rest(
      samples, std::make_unique<RecursiveQrEstimator>(VectorXd::Zero(4), RecursiveQrOptions{lambda}));
  for (const auto& [name, r] : {std::pair{"plain RLS", r_plain}, std::pair{"RLS floor 1", r_floor},
                                std::pair{"RLS directional", r_dir}, std::pair{"QR", r_qr}}) {
    std::printf("[measured] %s: error at 5 s %.3e, max at rest %.3e, final %.3e, min eig(A) %.3e\n", name,
                r.error_at_5s, r.max_error_rest, r.final_error, r.min_information);
  }
  EXPECT_GE(r_floor.min_information, 1.0 * (1.0 - 1e-9));  // the floor holds
  const double noise_total = 60000.0 * noise_per_update;
  const double fraction = noise_total / (r_dir.min_information + noise_total);
  std::printf("[measured] directional: noise information over 60 s %.3e, kept %.3e, derived bound %.3e\n",
              noise_total, r_dir.min_information, fraction * r_plain.max_error_rest);
  EXPECT_GT(r_dir.min_information, 1e2);  // no wind-up: what the exciting phase taught is kept
  EXPECT_LT(r_dir.max_error_rest, fraction * r_plain.max_error_rest + r_dir.error_at_5s);
  EXPECT_LT(r_dir.max_error_rest, 0.05);
  EXPECT_LT(r_dir.max_error_rest, 0.1 * r_plain.max_error_rest);
}

TEST(ArmEstimation, PayloadChangeReconverges) {
  const Model light = builtin_robot("thesis2link");
  const Model heavy = thesis_two_link(0.7, 0.5, 10.0, 10.0);
  const double switch_time = 3.0;
  const auto samples = bullet_exciting_run(light, 15.0, {switch_time, 1, 10.0});
  const VectorXd before = test::planar_zeta(light), after = test::planar_zeta(heavy);
  const double lambda = 0.999;
  // What the data allow before the switch: the least-squares perturbation bound of their identity error,
  // weighted as the estimators weigh the rows (lambda per update), |error| <= |E_w| / sigma_min(X_w), plus
  // the prior's weight left at 3 s, delta lambda^3000 / lambda_min (relative). The floor (1) and the
  // ceiling (1e7) of the first estimator stay inactive when the information's eigenvalues lie between them
  // (asserted).
  double bound_before = 0.0;
  {
    FilteredRegressor reference(light, pipeline_options().filter);
    MatrixXd info = MatrixXd::Zero(4, 4);
    double e2 = 0.0;
    for (const Sample& s : samples) {
      if (s.t >= switch_time) break;
      reference.update(s.q, s.qd, s.tau);
      const MatrixXd w = ParameterSelection::planar(1).select_columns(reference.regressor());
      info = lambda * info + w.transpose() * w;
      e2 = lambda * e2 + (reference.target() - w * before).squaredNorm();
    }
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(info, Eigen::EigenvaluesOnly);
    ASSERT_GT(eig.eigenvalues().minCoeff(), 1.0);
    ASSERT_LT(eig.eigenvalues().maxCoeff(), 1e7);
    bound_before = std::sqrt(e2 / eig.eigenvalues().minCoeff()) / before.norm() +
                   1e-6 * std::pow(lambda, switch_time / kDt) / eig.eigenvalues().minCoeff();
    std::printf(
        "[measured] Bullet data before the switch: weighted lambda_min %.3e, max eigenvalue %.3e, "
        "relative bound %.3e\n",
        eig.eigenvalues().minCoeff(), eig.eigenvalues().maxCoeff(), bound_before);
  }
  // Under stationary excitation the weight of the data before the change decays like lambda^k, and the
  // estimate's error like lambda^k |after - before|: within 1 % of |after| once lambda^k <= 0.01 |after| /
  // |after - before| = 0.02, i.e. after ln(0.02)/ln(lambda) = 3.9 s. The filters' own transient (1/sigma =
  // 0.1 s) and the non-stationary excitation are allowed for by a factor 2: 8 s.
  const double predicted = std::log(0.01 * after.norm() / (after - before).norm()) / std::log(lambda) * kDt;
  // The same run with Bullet's step halved: the data's error is first order in the step, so the estimate at
  // 3 s moves towards the true zeta by as much again as it is still off (Richardson: the fine run's error is
  // about the coarse-minus-fine difference; at most twice it, allowing the second-order remainder). This
  // oracle shares nothing with the regressor: an estimate converging to anything but the zeta Bullet was
  // given fails it, whatever the identity error the regressor reports.
  const auto finer = test::simulate_bullet(light, test::exciting_torque, 15.0, kDt, VectorXd::Zero(2),
                                           VectorXd::Zero(2), 2 * kSubsteps, {switch_time, 1, 10.0});
  auto make = [&](int method, const char*& name) -> std::unique_ptr<ParameterEstimator> {
    if (method == 0) {
      name = "RLS exponential, floor 1, ceiling 1e7";
      return std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4),
                                                     RecursiveLeastSquaresOptions{lambda, 1e-6, 1.0, 1e7});
    }
    if (method == 1) {
      name = "RLS directional";
      RecursiveLeastSquaresOptions o{lambda, 1e-6};
      o.mode = Forgetting::Directional;
      return std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), o);
    }
    name = "QR";
    return std::make_unique<RecursiveQrEstimator>(VectorXd::Zero(4), RecursiveQrOptions{lambda});
  };
  for (int method = 0; method < 3; ++method) {
    const char* name = "";
    VectorXd estimate_before[2];
    double error_before = 0.0, settled = -1.0, final_error = 0.0, final_m2 = 0.0;
    for (int run = 0; run < 2; ++run) {
      SelfTuningEstimator pipeline(light, pipeline_options(), ParameterSelection::planar(1),
                                   make(method, name));
      for (const Sample& s : run == 0 ? samples : finer) {
        pipeline.add_sample(s.q, s.qd, s.tau);
        if (s.t < switch_time) {
          estimate_before[run] = pipeline.estimate();
          continue;
        }
        if (run == 1) continue;
        const double e = (pipeline.estimate() - after).norm() / after.norm();
        if (e > 0.01)
          settled = -1.0;
        else if (settled < 0.0)
          settled = s.t;
      }
      if (run == 0) {
        error_before = (estimate_before[0] - before).norm() / before.norm();
        final_error = (pipeline.estimate() - after).norm() / after.norm();
        final_m2 = pipeline.estimate()(1);
      }
    }
    const double fine_error = (estimate_before[1] - before).norm();
    const double step_change = (estimate_before[0] - estimate_before[1]).norm();
    std::printf(
        "[measured] payload 5 -> 10 kg, %s: error before switch %.3e (bound %.3e), within 1 %% from %.3f s "
        "after the switch (prediction %.2f s), final error %.3e, m2 %.4f; halved step: error %.3e, change "
        "%.3e\n",
        name, error_before, bound_before, settled - switch_time, predicted, final_error, final_m2,
        fine_error / before.norm(), step_change / before.norm());
    EXPECT_LT(error_before, bound_before);
    EXPECT_LT(fine_error, 2.0 * step_change);
    ASSERT_GT(settled, 0.0) << "never re-converged";
    EXPECT_LT(settled - switch_time, 2.0 * predicted);
  }
}

TEST(SelfTuningEstimator, DecimationUsesEverySample) {
  const Model model = builtin_robot("thesis2link");
  const auto samples = bullet_exciting_run(model, 3.0);
  auto make = [&](int decimation) {
    return SelfTuningEstimator(
        model, pipeline_options(decimation), ParameterSelection::planar(1),
        std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), RecursiveLeastSquaresOptions{1.0, 1e-6}));
  };
  SelfTuningEstimator every = make(1), tenth = make(10);
  int updates = 0;
  for (const Sample& s : samples) {
    every.add_sample(s.q, s.qd, s.tau);
    updates += tenth.add_sample(s.q, s.qd, s.tau) ? 1 : 0;
  }
  tenth.flush();  // 3001 samples: one left over
  EXPECT_EQ(updates, 300);
  EXPECT_EQ(tenth.absorbed_samples(), samples.size());
  // With lambda = 1 least squares does not depend on how the rows are grouped: equal up to rounding
  // (condition ~1e3 times a few hundred ulps).
  EXPECT_LT((every.estimate() - tenth.estimate()).norm(), 1e-9 * every.estimate().norm());
}

TEST(SelfTuningEstimator, RejectsBadInput) {
  const Model model = builtin_robot("thesis2link");
  auto rls = [] {
    return std::make_unique<RecursiveLeastSquares>(VectorXd::Zero(4), RecursiveLeastSquaresOptions{});
  };
  EXPECT_THROW(SelfTuningEstimator(model, pipeline_options(0), ParameterSelection::planar(1), rls()),
               std::invalid_argument);
  EXPECT_THROW(SelfTuningEstimator(model, pipeline_options(), ParameterSelection::planar(2), rls()),
               std::invalid_argument);
  EXPECT_THROW(SelfTuningEstimator(model, pipeline_options(), ParameterSelection::all(1), rls()),
               std::invalid_argument);
  EXPECT_THROW(SelfTuningEstimator(model, pipeline_options(), ParameterSelection::planar(1), nullptr),
               std::invalid_argument);
  SelfTuningEstimator pipeline(model, pipeline_options(), ParameterSelection::planar(1), rls());
  const auto samples = exciting_run(model, 0.5);
  for (const Sample& s : samples) pipeline.add_sample(s.q, s.qd, s.tau);
  const VectorXd before = pipeline.estimate();
  const std::size_t count = pipeline.samples();
  const VectorXd z2 = VectorXd::Zero(2);
  EXPECT_THROW(pipeline.add_sample(VectorXd::Zero(3), z2, z2), std::invalid_argument);
  EXPECT_THROW(pipeline.add_sample(z2, z2, VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(pipeline.add_sample(VectorXd::Constant(2, NAN), z2, z2), std::invalid_argument);
  EXPECT_THROW(pipeline.add_sample(z2, z2, VectorXd::Constant(2, INFINITY)), std::invalid_argument);
  EXPECT_EQ(pipeline.samples(), count);
  EXPECT_EQ(pipeline.estimate(), before);
  pipeline.reset();
  EXPECT_EQ(pipeline.samples(), 0u);
  EXPECT_EQ(pipeline.estimate(), VectorXd::Zero(4));
}

}  // namespace
}  // namespace ntvarm
