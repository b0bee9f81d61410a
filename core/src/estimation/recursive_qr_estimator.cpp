#include "ntvarm/estimation/recursive_qr_estimator.hpp"

#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ntvarm {

namespace {

const RecursiveQrOptions& checked(const RecursiveQrOptions& o) {
  if (!(o.forgetting > 0.0 && o.forgetting <= 1.0)) {
    throw std::invalid_argument("RecursiveQrEstimator: forgetting factor must be in (0, 1], got " +
                                std::to_string(o.forgetting));
  }
  return o;
}

}  // namespace

RecursiveQrEstimator::RecursiveQrEstimator(Eigen::VectorXd initial_estimate, RecursiveQrOptions options)
    : ParameterEstimator(std::move(initial_estimate), checked(options).forgetting, options.rank_tolerance),
      options_(options) {
  reset_state();
}

void RecursiveQrEstimator::reset_state() {
  const Eigen::Index p = parameter_count();
  factor_ = Eigen::MatrixXd::Zero(p + 1, p + 1);
  rank_ = 0;
}

Eigen::MatrixXd RecursiveQrEstimator::triangular_factor() const {
  const Eigen::Index p = parameter_count();
  return factor_.topLeftCorner(p, p);
}

Eigen::VectorXd RecursiveQrEstimator::reduced_targets() const {
  const Eigen::Index p = parameter_count();
  return factor_.col(p).head(p);
}

double RecursiveQrEstimator::least_squares_residual() const {
  const Eigen::Index p = parameter_count();
  return std::abs(factor_(p, p));
}

std::optional<Eigen::MatrixXd> RecursiveQrEstimator::covariance() const {
  const Eigen::Index p = parameter_count();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(p, p);
  cod.setThreshold(std::sqrt(options_.rank_tolerance));
  cod.compute(triangular_factor());
  const Eigen::MatrixXd r_pinv = cod.pseudoInverse();
  return Eigen::MatrixXd(r_pinv * r_pinv.transpose());
}

void RecursiveQrEstimator::absorb(const MatrixConstRef& rows, const VectorConstRef& targets,
                                  Eigen::VectorXd& estimate) {
  const Eigen::Index p = parameter_count();
  const Eigen::Index r = rows.rows();
  Eigen::MatrixXd stacked(p + 1 + r, p + 1);
  stacked.topRows(p + 1) = std::sqrt(options_.forgetting) * factor_;
  stacked.bottomLeftCorner(r, p) = rows;
  stacked.bottomRightCorner(r, 1) = targets;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(stacked);
  factor_ = qr.matrixQR().topRows(p + 1).triangularView<Eigen::Upper>();

  const Eigen::MatrixXd r_factor = factor_.topLeftCorner(p, p);
  const Eigen::VectorXd v = factor_.col(p).head(p);
  // The threshold must be set before compute(): Eigen fixes the solver's rank at decomposition time.
  const double threshold = std::sqrt(options_.rank_tolerance);
  if (options_.solution == QrSolution::Basic) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivoted(p, p);
    pivoted.setThreshold(threshold);
    pivoted.compute(r_factor);
    const Eigen::Index rank = pivoted.rank();
    rank_ = static_cast<int>(rank);
    // R P = Q [R11 R12; 0 ~0]: solve R11 z1 = (Q^T v)_1, z2 = 0, zeta = P z (7.69).
    const Eigen::VectorXd c = pivoted.householderQ().transpose() * v;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(p);
    z.head(rank) =
        pivoted.matrixR().topLeftCorner(rank, rank).triangularView<Eigen::Upper>().solve(c.head(rank));
    estimate = pivoted.colsPermutation() * z;
    return;
  }
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(p, p);
  cod.setThreshold(threshold);
  cod.compute(r_factor);
  rank_ = static_cast<int>(cod.rank());
  if (options_.solution == QrSolution::MinimumNorm) {
    estimate = cod.solve(v);
  } else {
    estimate += cod.solve(v - r_factor * estimate);
  }
}

}  // namespace ntvarm
