// Least squares by Householder QR for rank-deficient data (7.67-7.69), computed recursively on a fixed-size
// factor instead of the stored sample matrices X, Y.
//
// State: the upper-triangular (p+1) x (p+1) factor T = [[R, v], [0, rho]] of the forgetting-weighted
// augmented data [X | Y]. A block (W_k, y_k) is absorbed by a Householder QR of [sqrt(lambda) T ; W_k  y_k]
// (Eigen's HouseholderQR) and keeping the leading p+1 rows, so R^T R = sum lambda^(k-i) W_i^T W_i, R zeta = v
// is the reduced system (7.69) and |rho| is the minimal weighted residual norm |V_2| of (7.68). The thesis's
// row weight is lambda_thesis = sqrt(lambda), as for RecursiveLeastSquares.
//
// Numerical rank: the rank of R from a column-pivoted (complete orthogonal) decomposition, counting pivots
// above sqrt(rank_tolerance) times the largest (default 1e-4: the same rule as ParameterEstimator::rank()
// applied to R^T R). Solutions of the rank-deficient system:
//  - KeepUnexcited (default): zeta = zeta_prev + R^+ (v - R zeta_prev): least squares in the excited
//  directions,
//    unchanged in the unexcited ones (the right behaviour online, without persistent excitation);
//  - MinimumNorm: zeta = R^+ v;
//  - Basic: the thesis's choice after (7.69): the non-pivot components set to zero and the others solved from
//    the triangular system (ColPivHouseholderQR).
#pragma once

#include "ntvarm/estimation/parameter_estimator.hpp"

namespace ntvarm {

enum class QrSolution { KeepUnexcited, MinimumNorm, Basic };

struct RecursiveQrOptions {
  double forgetting = 1.0;  // lambda in (0, 1], per update
  QrSolution solution = QrSolution::KeepUnexcited;
  double rank_tolerance = 1e-8;  // on eigenvalues of R^T R; pivots of R are compared with its square root
};

class RecursiveQrEstimator final : public ParameterEstimator {
 public:
  RecursiveQrEstimator(Eigen::VectorXd initial_estimate, RecursiveQrOptions options);

  /// Numerical rank of R (see above).
  int rank() const override { return rank_; }
  /// Pseudo-inverse of R^T R (covariance over the excited subspace, up to the noise variance).
  std::optional<Eigen::MatrixXd> covariance() const override;
  /// R (p x p) and v (p) of (7.69), and |rho|, the minimal weighted residual norm.
  Eigen::MatrixXd triangular_factor() const;
  Eigen::VectorXd reduced_targets() const;
  double least_squares_residual() const;

  const RecursiveQrOptions& options() const { return options_; }

 private:
  void absorb(const MatrixConstRef& rows, const VectorConstRef& targets, Eigen::VectorXd& estimate) override;
  void reset_state() override;

  RecursiveQrOptions options_;
  Eigen::MatrixXd factor_;  // T, (p+1) x (p+1), upper triangular
  int rank_ = 0;
};

}  // namespace ntvarm
