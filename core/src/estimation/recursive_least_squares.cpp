#include "ntvarm/estimation/recursive_least_squares.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ntvarm {

namespace {

const RecursiveLeastSquaresOptions& checked(const RecursiveLeastSquaresOptions& o) {
  if (!(o.forgetting > 0.0 && o.forgetting <= 1.0)) {
    throw std::invalid_argument("RecursiveLeastSquares: forgetting factor must be in (0, 1], got " +
                                std::to_string(o.forgetting));
  }
  if (!(o.initial_information > 0.0) || !std::isfinite(o.initial_information)) {
    throw std::invalid_argument("RecursiveLeastSquares: initial information must be positive and finite");
  }
  if (!(o.information_floor >= 0.0) || !std::isfinite(o.information_floor)) {
    throw std::invalid_argument("RecursiveLeastSquares: information floor must be finite and >= 0");
  }
  if (!(o.information_ceiling > o.information_floor)) {
    throw std::invalid_argument("RecursiveLeastSquares: information ceiling must exceed the floor");
  }
  if (o.mode == Forgetting::Directional && o.information_floor > 0.0) {
    throw std::invalid_argument(
        "RecursiveLeastSquares: directional forgetting never lowers the information, so the floor (for "
        "exponential forgetting) must be 0");
  }
  if (!(o.excitation_forgetting > 0.0 && o.excitation_forgetting < 1.0)) {
    throw std::invalid_argument("RecursiveLeastSquares: excitation forgetting must be in (0, 1)");
  }
  if (!(o.excitation_threshold >= 0.0) || !std::isfinite(o.excitation_threshold)) {
    throw std::invalid_argument("RecursiveLeastSquares: excitation threshold must be finite and >= 0");
  }
  return o;
}

}  // namespace

RecursiveLeastSquares::RecursiveLeastSquares(Eigen::VectorXd initial_estimate,
                                             RecursiveLeastSquaresOptions options)
    : ParameterEstimator(std::move(initial_estimate), checked(options).forgetting, options.rank_tolerance),
      options_(options) {
  reset_state();
}

void RecursiveLeastSquares::reset_state() {
  information_ =
      options_.initial_information * Eigen::MatrixXd::Identity(parameter_count(), parameter_count());
  excitation_ = Eigen::MatrixXd::Zero(parameter_count(), parameter_count());
}

std::optional<Eigen::MatrixXd> RecursiveLeastSquares::covariance() const {
  return Eigen::MatrixXd(
      information_.ldlt().solve(Eigen::MatrixXd::Identity(parameter_count(), parameter_count())));
}

void RecursiveLeastSquares::absorb(const MatrixConstRef& rows, const VectorConstRef& targets,
                                   Eigen::VectorXd& estimate) {
  const double lambda = options_.forgetting;
  if (options_.mode == Forgetting::Directional && lambda < 1.0) {
    // Forget (by lambda, as a congruence so A stays positive definite) only in the eigen-directions of the
    // recent excitation above the threshold.
    excitation_ *= options_.excitation_forgetting;
    excitation_.noalias() += rows.transpose() * rows;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(excitation_);
    const Eigen::Index p = parameter_count();
    Eigen::MatrixXd excited = Eigen::MatrixXd::Zero(p, p);
    for (Eigen::Index i = 0; i < p; ++i) {
      if (eig.eigenvalues()(i) > options_.excitation_threshold) {
        excited.noalias() += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose();
      }
    }
    const Eigen::MatrixXd shrink = Eigen::MatrixXd::Identity(p, p) - (1.0 - std::sqrt(lambda)) * excited;
    information_ = shrink * information_ * shrink;
  } else {
    information_ *= lambda;
  }
  if (options_.information_floor > 0.0) {
    information_.diagonal().array() += (1.0 - lambda) * options_.information_floor;
  }
  information_.noalias() += rows.transpose() * rows;
  const Eigen::VectorXd error = targets - rows * estimate;
  estimate.noalias() += information_.ldlt().solve(rows.transpose() * error);

  // The trace bounds the largest eigenvalue from above: the eigen-decomposition is needed only near the
  // ceiling.
  const double ceiling = options_.information_ceiling;
  if (std::isfinite(ceiling) && information_.trace() > ceiling) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information_, Eigen::EigenvaluesOnly);
    const double largest = eig.eigenvalues().maxCoeff();
    if (largest > ceiling) {
      const double floor = options_.information_floor;
      const double shrink = (ceiling - floor) / (largest - floor);
      information_ *= shrink;
      information_.diagonal().array() += (1.0 - shrink) * floor;
    }
  }
}

}  // namespace ntvarm
