#include "ntvarm/estimation/self_tuning_estimator.hpp"

#include <stdexcept>
#include <string>

namespace ntvarm {

SelfTuningEstimator::SelfTuningEstimator(const Model& model, SelfTuningEstimatorOptions options,
                                         ParameterSelection selection,
                                         std::unique_ptr<ParameterEstimator> estimator)
    : dof_(static_cast<Eigen::Index>(model.dof())),
      options_(options),
      filter_(model, options.filter),
      selection_(std::move(selection)),
      estimator_(std::move(estimator)) {
  if (!estimator_) throw std::invalid_argument("SelfTuningEstimator: no estimator");
  if (options_.decimation < 1) {
    throw std::invalid_argument("SelfTuningEstimator: decimation must be >= 1, got " +
                                std::to_string(options_.decimation));
  }
  const auto unknown = static_cast<int>(filter_.unknown_links().size());
  if (selection_.links() != unknown) {
    throw std::invalid_argument("SelfTuningEstimator: selection covers " +
                                std::to_string(selection_.links()) + " links, the filter estimates " +
                                std::to_string(unknown));
  }
  if (estimator_->parameter_count() != selection_.size()) {
    throw std::invalid_argument("SelfTuningEstimator: estimator has " +
                                std::to_string(estimator_->parameter_count()) + " parameters, selection " +
                                std::to_string(selection_.size()));
  }
  model_parameters_ = inertial_parameters(model);
  unknown_nominal_.resize(10 * unknown);
  for (int c = 0; c < unknown; ++c) {
    unknown_nominal_.segment(10 * c, 10) = model_parameters_.segment(10 * filter_.unknown_links()[c], 10);
  }
  pending_rows_.resize(options_.decimation * dof_, selection_.size());
  pending_targets_.resize(options_.decimation * dof_);
}

bool SelfTuningEstimator::add_sample(const VectorRef& q, const VectorRef& qd, const VectorRef& tau_applied) {
  if (q.size() != dof_ || qd.size() != dof_ || tau_applied.size() != dof_) {
    throw std::invalid_argument("SelfTuningEstimator::add_sample: sizes q " + std::to_string(q.size()) +
                                ", qd " + std::to_string(qd.size()) + ", tau " +
                                std::to_string(tau_applied.size()) + ", expected " + std::to_string(dof_));
  }
  if (!q.allFinite() || !qd.allFinite() || !tau_applied.allFinite()) {
    throw std::invalid_argument("SelfTuningEstimator::add_sample: non-finite q, qd or tau");
  }
  filter_.update(q, qd, tau_applied);
  ++samples_;
  if (samples_ <= options_.warmup_samples) {
    absorbed_ = samples_;
    return false;
  }
  const Eigen::MatrixXd& w = filter_.regressor();
  pending_rows_.middleRows(pending_samples_ * dof_, dof_) = selection_.select_columns(w);
  pending_targets_.segment(pending_samples_ * dof_, dof_) =
      filter_.target() - selection_.unselected_contribution(w, unknown_nominal_);
  ++pending_samples_;
  if (pending_samples_ < options_.decimation) return false;
  return flush();
}

bool SelfTuningEstimator::flush() {
  if (pending_samples_ == 0) return false;
  const Eigen::Index rows = pending_samples_ * dof_;
  estimator_->update(pending_rows_.topRows(rows), pending_targets_.head(rows));
  pending_samples_ = 0;
  absorbed_ = samples_;
  return true;
}

Eigen::VectorXd SelfTuningEstimator::parameters() const {
  const Eigen::VectorXd unknown = selection_.insert(estimator_->estimate(), unknown_nominal_);
  Eigen::VectorXd full = model_parameters_;
  const auto& links = filter_.unknown_links();
  for (std::size_t c = 0; c < links.size(); ++c) {
    full.segment(10 * links[c], 10) = unknown.segment(10 * static_cast<Eigen::Index>(c), 10);
  }
  return full;
}

void SelfTuningEstimator::reset() {
  filter_.reset();
  estimator_->reset();
  pending_samples_ = 0;
  samples_ = absorbed_ = 0;
}

}  // namespace ntvarm
