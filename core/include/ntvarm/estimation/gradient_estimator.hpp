// The gradient adaptation law (7.60), zeta' = Gamma W^T (y - W zeta), integrated with the sample period over
// the rows of a block (each row block of one sample contributes dt * W^T e). It solves the matching problem
// (7.59): with exact data L = |zeta - zeta_true|^2 / 2 never increases (7.61), and it converges at a rate set
// by Gamma times the smallest eigenvalue of the time-averaged W^T W, so it needs persistent excitation; under
// disturbances (7.63) the convergence is not guaranteed.
//
// Discrete stability: the step zeta += dt Gamma W^T e contracts only while dt * Gamma * lambda_max(W^T W)
// < 2. The optional normalization mu divides the step by 1 + mu |W|_F^2, which keeps it stable for any
// excitation once mu >= dt * Gamma / 2 (with mu = 0 this is the thesis's law).
#pragma once

#include "ntvarm/estimation/parameter_estimator.hpp"

namespace ntvarm {

struct GradientEstimatorOptions {
  double gain = 1.0;           // Gamma [1/s per unit of W^T W]
  double dt = 1e-3;            // sample period the rows were taken at [s]
  double normalization = 0.0;  // mu >= 0
  double rank_tolerance = 1e-8;
};

class GradientEstimator final : public ParameterEstimator {
 public:
  GradientEstimator(Eigen::VectorXd initial_estimate, GradientEstimatorOptions options);

  const GradientEstimatorOptions& options() const { return options_; }

 private:
  void absorb(const MatrixConstRef& rows, const VectorConstRef& targets, Eigen::VectorXd& estimate) override;
  void reset_state() override {}

  GradientEstimatorOptions options_;
};

}  // namespace ntvarm
