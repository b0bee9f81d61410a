// Recursive least squares with a forgetting factor (7.64-7.66), kept in information form and computed without
// storing samples: after the block (W_k, y_k)
//   A_k    = lambda A_{k-1} + (1 - lambda) a_min I + W_k^T W_k
//   zeta_k = zeta_{k-1} + A_k^{-1} W_k^T (y_k - W_k zeta_{k-1})
// With a_min = 0 this is the exact minimizer of sum_i lambda^(k-i) |y_i - W_i zeta|^2 plus the prior
// lambda^k delta |zeta - zeta_0|^2 (A_0 = delta I), i.e. Z of (7.66). The thesis writes the same weights as
// row weights, lambda_thesis^(2(k-i)) in (7.65), so lambda = lambda_thesis^2.
//
// Bounded forgetting (beyond the thesis). Without persistent excitation, lambda < 1 drives the information in
// unexcited directions to zero (covariance wind-up): the gain grows without bound and noise drives the
// estimate away. The floor term (1 - lambda) a_min I is forgetting towards a_min I instead of towards 0: if A
// >= a_min I it stays so, and unexcited directions keep a finite gain (they hold their estimate). The ceiling
// a_max bounds the largest eigenvalue (after the estimate is updated with the unscaled A_k, A_k is shrunk
// towards a_min I until lambda_max = a_max), so the estimator keeps reacting to a parameter change however
// long it has been excited. Defaults (a_min = 0, a_max = infinity) give the thesis's plain estimator.
//
// Directional forgetting (beyond the thesis; the subspace form of Cao & Schwartz, Automatica 36, 2000). The
// floor keeps the gain finite but does not stop the drift: measurement noise still excites every direction a
// little, and in directions excited by noise alone the regression converges to an errors-in-variables answer
// (at rest, the noise of the known links' part F_* correlates with the noise of W). Directional forgetting
// forgets only in the currently excited subspace: with the recent excitation E_k = mu E_{k-1} + W_k^T W_k (a
// short memory, mu = excitation_forgetting, default 0.99 per update) and Pi the projector on its
// eigen-directions above `excitation_threshold` (set above what noise alone gives to E),
//   A_k = T A_{k-1} T + W^T W,   T = I - (1 - sqrt(lambda)) Pi,
// so excited directions are forgotten exactly as with exponential forgetting (same memory, same tracking) and
// directions no longer excited keep the information of their last excitation (no wind-up, and noise moves the
// estimate there only at the rate (noise information) / (kept information)). E's memory must be short against
// A's (1 / (1 - lambda)) or A decays while E still remembers the excitation.
#pragma once

#include <limits>

#include "ntvarm/estimation/parameter_estimator.hpp"

namespace ntvarm {

enum class Forgetting { Exponential, Directional };

struct RecursiveLeastSquaresOptions {
  double forgetting = 1.0;            // lambda in (0, 1], per update
  double initial_information = 1e-6;  // delta > 0: weight of the initial estimate, A_0 = delta I
  double information_floor = 0.0;     // a_min >= 0
  double information_ceiling = std::numeric_limits<double>::infinity();  // a_max > a_min
  double rank_tolerance = 1e-8;
  Forgetting mode = Forgetting::Exponential;  // Directional requires information_floor = 0
  double excitation_threshold = 1.0;          // Directional: eigenvalue of E that counts as excited
  double excitation_forgetting = 0.99;        // Directional: mu, memory of E in updates 1 / (1 - mu)
};

class RecursiveLeastSquares final : public ParameterEstimator {
 public:
  RecursiveLeastSquares(Eigen::VectorXd initial_estimate, RecursiveLeastSquaresOptions options);

  /// A_k, including the prior and the floor (what the gain uses).
  const Eigen::MatrixXd& information() const { return information_; }
  /// A_k^{-1}: the estimate covariance divided by the noise variance.
  std::optional<Eigen::MatrixXd> covariance() const override;

  const RecursiveLeastSquaresOptions& options() const { return options_; }
  /// E_k, the recent excitation (directional forgetting only; zero otherwise).
  const Eigen::MatrixXd& excitation() const { return excitation_; }

 private:
  void absorb(const MatrixConstRef& rows, const VectorConstRef& targets, Eigen::VectorXd& estimate) override;
  void reset_state() override;

  RecursiveLeastSquaresOptions options_;
  Eigen::MatrixXd information_;
  Eigen::MatrixXd excitation_;
};

}  // namespace ntvarm
