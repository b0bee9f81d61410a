#include "ntvarm/mrac/multivariable_mrac.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ntvarm::mrac {
namespace {

// Companion form of q'' = a1 q' + a0 q + k_p (u + g) with y = [q', q] (Section 5.2.3): y' = -A_p y + B_p (u +
// g).
Eigen::MatrixXd companion_plant_matrix(double a1, double a0) {
  Eigen::MatrixXd A(2, 2);
  A << -a1, -a0, -1.0, 0.0;
  return A;
}
Eigen::MatrixXd input_column(double k) { return Eigen::Vector2d(k, 0.0); }

MultivariableMracParams model_params() {
  MultivariableMracParams p;
  p.A_m = (Eigen::MatrixXd(2, 2) << 6.0, 9.0, -1.0, 0.0).finished();  // q_m'' + 6 q_m' + 9 q_m = r
  p.B_m = input_column(1.0);
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  return p;
}

Eigen::VectorXd reference(double t) {
  return Eigen::VectorXd::Constant(1, 9.0 * (std::sin(t) + 0.5 * std::sin(2.7 * t)));
}

MimoPlant companion_plant(double a1, double a0, double k_p, double g) {
  MimoPlant plant;
  plant.name = "companion";
  plant.initial_state = Eigen::Vector2d(0.0, 0.5);
  const Eigen::MatrixXd A_p = companion_plant_matrix(a1, a0), B_p = input_column(k_p);
  plant.derivative = [A_p, B_p, g](double, const Eigen::VectorXd& y, const Eigen::VectorXd& u) {
    return Eigen::VectorXd(-A_p * y + B_p * (u + Eigen::VectorXd::Constant(1, g)));
  };
  return plant;
}

TEST(MultivariableMrac, LyapunovSolution) {
  Eigen::MatrixXd A(3, 3);
  A << 4.0, 1.0, -2.0, 0.5, 3.0, 1.0, 0.0, -1.0, 2.0;
  const Eigen::MatrixXd Q = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  const Eigen::MatrixXd P = solve_lyapunov(A, Q);
  EXPECT_LT((0.5 * (A.transpose() * P + P * A) - Q).norm(), 1e-12 * P.norm());
  EXPECT_THROW(solve_lyapunov(-A, Q), std::invalid_argument);  // -(-A) not Hurwitz: P indefinite
  EXPECT_THROW(solve_lyapunov(A, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
}

TEST(MultivariableMrac, IdealParametersMatchTheModel) {
  const MultivariableMracParams p = model_params();
  const Eigen::MatrixXd A_p = companion_plant_matrix(1.0, 2.0), B_p = input_column(2.0);
  const Eigen::VectorXd g_p = Eigen::VectorXd::Constant(1, 0.7);
  EXPECT_LT(matching_residual(A_p, B_p, p.A_m, p.B_m), 1e-14);
  const MultivariableIdealParameters ideal = multivariable_ideal_parameters(A_p, B_p, g_p, p.A_m, p.B_m);
  // u = (I - Theta_b*)^{-1} (Theta_a* y + theta_g* + r) must turn the plant into the model, for any y and r.
  const Eigen::Vector2d y(0.3, -1.2);
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(1, 2.5);
  const Eigen::VectorXd u =
      (Eigen::MatrixXd::Identity(1, 1) - ideal.theta_b).inverse() * (ideal.theta_a * y + ideal.theta_g + r);
  const Eigen::VectorXd plant = -A_p * y + B_p * (u + g_p);
  const Eigen::VectorXd model = -p.A_m * y + p.B_m * r;
  EXPECT_LT((plant - model).norm(), 1e-13);
}

// Plant q'' = -5.5 q' - 8.5 q + 3 (u + g): Theta* = [-2, -0.5, -0.5].
constexpr double kA1 = -5.5, kA0 = -8.5, kKp = 3.0;

TEST(MultivariableMrac, LtiLawConvergesWithNonincreasingLyapunovFunction) {
  // Law (2.7)-(2.10): sigma = 0, alpha = 1, no bias. (2.7) divides by I - Theta_b, so Theorem 2.2 silently
  // needs Theta_b to stay away from I: with an unstable plant far from the model (q'' = q' + 2q + 2u) the
  // adaptation drives Theta_b through 1 within 2 s and u through infinity. Here the plant is chosen so that
  // L nonincreasing guarantees it: |Theta_b - Theta_b*| <= sqrt(L(0)) < 1 - Theta_b* (checked below).
  const MultivariableMrac controller(model_params());
  const double h = 1e-3;
  const MracRun run =
      simulate_multivariable(companion_plant(kA1, kA0, kKp, 0.0), controller, reference,
                             Eigen::Vector2d(0.0, 0.0), SimulationOptions{60.0, h, 1, 1e6}, "mimo_lti");
  ASSERT_FALSE(run.summary.diverged);
  const MultivariableIdealParameters ideal = multivariable_ideal_parameters(
      companion_plant_matrix(kA1, kA0), input_column(kKp), Eigen::VectorXd::Zero(1), controller.params().A_m,
      controller.params().B_m);
  Eigen::RowVector3d theta_star;
  theta_star << ideal.theta_b, ideal.theta_a;
  const Eigen::MatrixXd& P = controller.lyapunov_matrix();
  const Eigen::Vector2d e0(0.0, 0.5);
  ASSERT_LT(std::sqrt(e0.dot(P * e0) + theta_star.squaredNorm()), 1.0 - ideal.theta_b(0, 0));
  const auto& t = run.column("time");
  std::vector<double> L(t.size()), eQe(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Vector2d e(run.column("error_0")[k], run.column("error_1")[k]);
    const Eigen::RowVector3d phi(run.column("theta_0_0")[k] - theta_star(0),
                                 run.column("theta_0_1")[k] - theta_star(1),
                                 run.column("theta_0_2")[k] - theta_star(2));
    L[k] = e.dot(P * e) + phi.squaredNorm();
    eQe[k] = e.dot(controller.params().Q * e);
  }
  // L' = -2 e^T Q e <= 0: any rise is RK4 error (O(h^5) per step, < 1e-12 L(0) at h = 1e-3).
  double worst_rise = 0.0;
  for (std::size_t k = 1; k < L.size(); ++k) worst_rise = std::max(worst_rise, L[k] - L[k - 1]);
  EXPECT_LE(worst_rise, 1e-12 * L.front());
  double integral = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) integral += h * (eQe[k] + eQe[k - 1]);  // 2 * trapezoid
  EXPECT_NEAR(L.front() - L.back(), integral, 1e-5 * (L.front() - L.back()));

  double early = 0.0, late = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double e = std::hypot(run.column("error_0")[k], run.column("error_1")[k]);
    if (t[k] < 10.0) early = std::max(early, e);
    if (t[k] >= 50.0) late = std::max(late, e);
  }
  std::printf("multivariable LTI: max|e| first 10 s = %.4g, last 10 s = %.4g, theta_b = %.4f (ideal %.4f)\n",
              early, late, run.column("theta_0_0").back(), theta_star(0));
  // e -> 0 follows from the energy balance above (int e^T Q e finite) and e' bounded (Barbalat); the three
  // parameters are only weakly excited by two sines, so the tail is slow: asserted is a 20-fold reduction
  // (measured 44-fold).
  EXPECT_LT(late, 0.05 * early);
}

TEST(MultivariableMrac, NtvLawBiasColumnCompensatesDisturbance) {
  // Law (5.16)/(5.22) (sigma = 0.1, alpha = 0.01) on a plant with a constant input disturbance g = 2: the
  // sigma leakage keeps Theta from reaching Theta*, so without the bias column the disturbance's share
  // remains (measured max|e| 12 after 10 s); the adaptive bias theta_g removes most of it (measured 0.19).
  // Larger sigma or gain 1/alpha give bursts here (I - Theta_b nearly singular), which (5.22) does not
  // prevent.
  MultivariableMracParams with_bias = model_params();
  with_bias.sigma = 0.1;
  with_bias.alpha = 0.01;
  with_bias.with_bias = true;
  MultivariableMracParams without_bias = with_bias;
  without_bias.with_bias = false;
  auto run = [](const MultivariableMracParams& p) {
    const MracRun r =
        simulate_multivariable(companion_plant(kA1, kA0, kKp, 2.0), MultivariableMrac(p), reference,
                               Eigen::Vector2d(0.0, 0.0), SimulationOptions{30.0, 1e-3, 1, 1e6}, "ntv");
    EXPECT_FALSE(r.summary.diverged);
    double worst = 0.0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (r.column("time")[k] >= 10.0)
        worst = std::max(worst, std::hypot(r.column("error_0")[k], r.column("error_1")[k]));
    }
    return worst;
  };
  const double e_with = run(with_bias), e_without = run(without_bias);
  std::printf("multivariable NTV law, max|e| after 10 s: with theta_g %.4g, without %.4g\n", e_with,
              e_without);
  EXPECT_LT(e_with, 0.25 * e_without);
}

TEST(MultivariableMrac, RejectsBadInput) {
  MultivariableMracParams p = model_params();
  p.B_m = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(MultivariableMrac{p}, std::invalid_argument);
  p = model_params();
  p.alpha = 0.0;
  EXPECT_THROW(MultivariableMrac{p}, std::invalid_argument);
  const MultivariableMrac controller(model_params());
  auto wrong_reference = [](double) { return Eigen::VectorXd::Zero(2); };
  EXPECT_THROW(simulate_multivariable(companion_plant(1.0, 2.0, 2.0, 0.0), controller, wrong_reference,
                                      Eigen::Vector2d(0.0, 0.0), SimulationOptions{}, "bad"),
               std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::mrac
