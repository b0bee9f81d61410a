#include "ntvarm/estimation/gradient_estimator.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm {

namespace {

const GradientEstimatorOptions& checked(const GradientEstimatorOptions& o) {
  if (!(o.gain > 0.0) || !std::isfinite(o.gain))
    throw std::invalid_argument("GradientEstimator: gain must be > 0");
  if (!(o.dt > 0.0) || !std::isfinite(o.dt)) throw std::invalid_argument("GradientEstimator: dt must be > 0");
  if (!(o.normalization >= 0.0) || !std::isfinite(o.normalization)) {
    throw std::invalid_argument("GradientEstimator: normalization must be >= 0");
  }
  return o;
}

}  // namespace

GradientEstimator::GradientEstimator(Eigen::VectorXd initial_estimate, GradientEstimatorOptions options)
    : ParameterEstimator(std::move(initial_estimate), 1.0, checked(options).rank_tolerance),
      options_(options) {}

void GradientEstimator::absorb(const MatrixConstRef& rows, const VectorConstRef& targets,
                               Eigen::VectorXd& estimate) {
  const Eigen::VectorXd error = targets - rows * estimate;  // Delta u~ of (7.59)
  const double step = options_.gain * options_.dt / (1.0 + options_.normalization * rows.squaredNorm());
  estimate.noalias() += step * (rows.transpose() * error);  // (7.60)
}

}  // namespace ntvarm
