// The common interface of the online parameter estimators of Section 7.4: each absorbs blocks of linear
// equations W_k zeta = y_k (rows of the filtered regressor W = dF/dzeta and targets y = u - F_*, 7.57) and
// keeps an estimate of zeta.
//
// Every update() validates its input first (sizes, finite entries) and throws std::invalid_argument naming
// the problem before touching any state, so a bad sample never corrupts the estimate.
//
// Diagnostics are computed from the data information D_k = lambda D_{k-1} + W_k^T W_k (prior and any
// regularization excluded), so they describe what the data excite:
//  - rank(): the number of eigenvalues of D above rank_tolerance * its largest eigenvalue (default 1e-8, i.e.
//    singular values of the square-root information below 1e-4 of the largest: a direction excited 10^4 times
//    less than the best one would carry 10^4 times the noise-to-signal ratio, so it counts as unexcited);
//  - condition(): largest / smallest eigenvalue of D (infinity when singular).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "ntvarm/estimation/physical_consistency.hpp"

namespace ntvarm {

using MatrixConstRef = Eigen::Ref<const Eigen::MatrixXd>;
using VectorConstRef = Eigen::Ref<const Eigen::VectorXd>;

class ParameterEstimator {
 public:
  virtual ~ParameterEstimator() = default;

  /// Absorbs the block rows * zeta = targets (rows: r x p, targets: r). One call is one update: forgetting
  /// factors act once per call. An empty block (r = 0) changes nothing.
  void update(const MatrixConstRef& rows, const VectorConstRef& targets);

  /// Current estimate (p).
  const Eigen::VectorXd& estimate() const { return estimate_; }
  /// Replaces the estimate (a warm start, e.g. the thesis's "training"); keeps the information.
  void set_estimate(const VectorConstRef& estimate);
  /// Back to the initial estimate and the initial information.
  void reset();

  /// Projection applied after every update (and to set_estimate); std::nullopt switches it off.
  void set_projection(std::optional<PhysicalConsistencyProjection> projection);
  const std::optional<PhysicalConsistencyProjection>& projection() const { return projection_; }

  Eigen::Index parameter_count() const { return estimate_.size(); }
  std::size_t updates() const { return updates_; }

  /// Data information D (p x p), see above.
  const Eigen::MatrixXd& data_information() const { return data_information_; }
  /// Numerical rank of the data information (see above).
  virtual int rank() const;
  /// Condition number of the data information (infinity if singular).
  double condition() const;
  /// Estimate covariance up to the noise variance, where the method has one (least squares); else nullopt.
  virtual std::optional<Eigen::MatrixXd> covariance() const { return std::nullopt; }

  /// RMS over the last block of targets - rows * estimate before the update (a priori) and after it.
  double prediction_error() const { return prediction_error_; }
  double residual() const { return residual_; }

  double rank_tolerance() const { return rank_tolerance_; }

 protected:
  /// forgetting: the data information's decay per update (diagnostics only for estimators without one).
  ParameterEstimator(Eigen::VectorXd initial_estimate, double forgetting, double rank_tolerance);

  /// The method's update of `estimate` (already validated input, r >= 1).
  virtual void absorb(const MatrixConstRef& rows, const VectorConstRef& targets,
                      Eigen::VectorXd& estimate) = 0;
  /// The method's own state back to its initial value.
  virtual void reset_state() = 0;

  /// Number of eigenvalues of a symmetric positive-semidefinite matrix above tolerance * the largest.
  static int numerical_rank(const Eigen::MatrixXd& information, double tolerance);

 private:
  Eigen::VectorXd initial_;
  Eigen::VectorXd estimate_;
  Eigen::MatrixXd data_information_;
  double data_forgetting_ = 1.0;
  double rank_tolerance_ = 1e-8;
  std::optional<PhysicalConsistencyProjection> projection_;
  std::size_t updates_ = 0;
  double prediction_error_ = 0.0;
  double residual_ = 0.0;
};

}  // namespace ntvarm
