// The estimation half of the self-tuning computed-torque scheme (Chapter 7) as one object: a
// FilteredRegressor turns each control-rate sample (q, qd, applied torque) into rows W (7.56) and targets u -
// F_* (7.57); the rows of `decimation` consecutive samples are stacked and handed to a ParameterEstimator in
// one update, so the estimator can run slower than the control loop while still using every sample.
//
// Parameters of the unknown links that the selection leaves out are held at the model's values: their
// contribution W_unselected * theta_model is moved to the target side (for the planar selection on a planar
// arm those columns are zero anyway).
//
// Forgetting factors act once per estimator update, i.e. once every `decimation` samples: a per-sample factor
// lambda_s corresponds to lambda_s^decimation.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>

#include "ntvarm/dynamics/filtered_regressor.hpp"
#include "ntvarm/estimation/parameter_estimator.hpp"
#include "ntvarm/estimation/parameter_selection.hpp"

namespace ntvarm {

struct SelfTuningEstimatorOptions {
  FilteredRegressorOptions filter;
  int decimation = 1;  // samples per estimator update (>= 1)
  std::size_t warmup_samples =
      0;  // first samples only fill the filters (their start-up transient is dropped)
};

class SelfTuningEstimator {
 public:
  /// The selection must match the filter's unknown links (10 columns per unknown link) and the estimator its
  /// size; otherwise std::invalid_argument.
  SelfTuningEstimator(const Model& model, SelfTuningEstimatorOptions options, ParameterSelection selection,
                      std::unique_ptr<ParameterEstimator> estimator);

  /// One control-rate sample: state at step k and the torque applied from k to k+1. Updates the estimator
  /// when `decimation` samples have accumulated. Throws std::invalid_argument (nothing changed) for wrong
  /// sizes or non-finite values. Returns true if the estimator was updated.
  bool add_sample(const VectorRef& q, const VectorRef& qd, const VectorRef& tau_applied);
  /// Absorbs the rows accumulated so far (fewer than `decimation` samples) now; false if there were none.
  bool flush();

  /// Reduced estimate (selection order), e.g. the thesis's zeta.
  const Eigen::VectorXd& estimate() const { return estimator_->estimate(); }
  /// All 10 n parameters for a controller: known links and unselected entries from the model, the rest
  /// from the estimate.
  Eigen::VectorXd parameters() const;
  /// Number of samples absorbed into the estimate; the estimate belongs to the sample with index
  /// absorbed_samples() - 1 (0-based), the stamp a node publishes it with.
  std::size_t absorbed_samples() const { return absorbed_; }
  std::size_t samples() const { return samples_; }

  /// Filters, pending rows and estimator back to their initial state.
  void reset();

  const ParameterEstimator& estimator() const { return *estimator_; }
  ParameterEstimator& estimator() { return *estimator_; }
  const FilteredRegressor& filter() const { return filter_; }
  const ParameterSelection& selection() const { return selection_; }

 private:
  Eigen::Index dof_ = 0;
  SelfTuningEstimatorOptions options_;
  FilteredRegressor filter_;
  ParameterSelection selection_;
  std::unique_ptr<ParameterEstimator> estimator_;
  Eigen::VectorXd model_parameters_;  // 10 n, the model's values for every link
  Eigen::VectorXd unknown_nominal_;   // 10 m, the model's values for the unknown links
  Eigen::MatrixXd pending_rows_;
  Eigen::VectorXd pending_targets_;
  int pending_samples_ = 0;
  std::size_t samples_ = 0;
  std::size_t absorbed_ = 0;
};

}  // namespace ntvarm
