#include "ntvarm/estimation/parameter_estimator.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ntvarm {

ParameterEstimator::ParameterEstimator(Eigen::VectorXd initial_estimate, double forgetting,
                                       double rank_tolerance)
    : initial_(std::move(initial_estimate)), data_forgetting_(forgetting), rank_tolerance_(rank_tolerance) {
  if (initial_.size() == 0) throw std::invalid_argument("ParameterEstimator: no parameters");
  if (!initial_.allFinite()) throw std::invalid_argument("ParameterEstimator: non-finite initial estimate");
  if (!(forgetting > 0.0 && forgetting <= 1.0)) {
    throw std::invalid_argument("ParameterEstimator: forgetting factor must be in (0, 1], got " +
                                std::to_string(forgetting));
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    throw std::invalid_argument("ParameterEstimator: rank tolerance must be in (0, 1), got " +
                                std::to_string(rank_tolerance));
  }
  estimate_ = initial_;
  data_information_ = Eigen::MatrixXd::Zero(initial_.size(), initial_.size());
}

void ParameterEstimator::update(const MatrixConstRef& rows, const VectorConstRef& targets) {
  const Eigen::Index p = estimate_.size();
  if (rows.cols() != p) {
    throw std::invalid_argument("ParameterEstimator::update: rows have " + std::to_string(rows.cols()) +
                                " columns, expected " + std::to_string(p));
  }
  if (rows.rows() != targets.size()) {
    throw std::invalid_argument("ParameterEstimator::update: " + std::to_string(rows.rows()) + " rows but " +
                                std::to_string(targets.size()) + " targets");
  }
  if (!rows.allFinite()) throw std::invalid_argument("ParameterEstimator::update: non-finite regressor rows");
  if (!targets.allFinite()) throw std::invalid_argument("ParameterEstimator::update: non-finite targets");
  if (rows.rows() == 0) return;

  const double scale = 1.0 / std::sqrt(static_cast<double>(rows.rows()));
  prediction_error_ = (targets - rows * estimate_).norm() * scale;
  data_information_ *= data_forgetting_;
  data_information_.noalias() += rows.transpose() * rows;
  absorb(rows, targets, estimate_);
  if (projection_) estimate_ = projection_->project(estimate_);
  residual_ = (targets - rows * estimate_).norm() * scale;
  ++updates_;
}

void ParameterEstimator::set_estimate(const VectorConstRef& estimate) {
  if (estimate.size() != estimate_.size()) {
    throw std::invalid_argument("ParameterEstimator::set_estimate: " + std::to_string(estimate.size()) +
                                " parameters, expected " + std::to_string(estimate_.size()));
  }
  if (!estimate.allFinite())
    throw std::invalid_argument("ParameterEstimator::set_estimate: non-finite estimate");
  estimate_ = projection_ ? projection_->project(estimate) : Eigen::VectorXd(estimate);
}

void ParameterEstimator::reset() {
  estimate_ = initial_;
  data_information_.setZero();
  updates_ = 0;
  prediction_error_ = residual_ = 0.0;
  reset_state();
}

void ParameterEstimator::set_projection(std::optional<PhysicalConsistencyProjection> projection) {
  if (projection && projection->size() != estimate_.size()) {
    throw std::invalid_argument("ParameterEstimator::set_projection: projection is for " +
                                std::to_string(projection->size()) + " parameters, estimator has " +
                                std::to_string(estimate_.size()));
  }
  projection_ = std::move(projection);
}

int ParameterEstimator::numerical_rank(const Eigen::MatrixXd& information, double tolerance) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& values = eig.eigenvalues();
  const double largest = values.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < values.size(); ++i) rank += values(i) > tolerance * largest ? 1 : 0;
  return rank;
}

int ParameterEstimator::rank() const { return numerical_rank(data_information_, rank_tolerance_); }

double ParameterEstimator::condition() const {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(data_information_, Eigen::EigenvaluesOnly);
  const double smallest = eig.eigenvalues().minCoeff();
  const double largest = eig.eigenvalues().maxCoeff();
  if (!(smallest > 0.0)) return std::numeric_limits<double>::infinity();
  return largest / smallest;
}

}  // namespace ntvarm
