#include "ntvarm/dynamics/filtered_regressor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ntvarm {

FilteredRegressor::FilteredRegressor(const Model& model, FilteredRegressorOptions options)
    : model_(model), data_(model), options_(std::move(options)) {
  if (!(options_.sigma > 0.0) || !std::isfinite(options_.sigma)) {
    throw std::invalid_argument("FilteredRegressor: sigma must be positive and finite");
  }
  if (!(options_.dt > 0.0) || !std::isfinite(options_.dt)) {
    throw std::invalid_argument("FilteredRegressor: dt must be positive and finite");
  }
  const int n = static_cast<int>(model.dof());
  unknown_ = options_.unknown_links.empty() ? std::vector<int>{n - 1} : options_.unknown_links;
  std::sort(unknown_.begin(), unknown_.end());
  unknown_.erase(std::unique(unknown_.begin(), unknown_.end()), unknown_.end());
  for (int link : unknown_) {
    if (link < 0 || link >= n) {
      throw std::invalid_argument("FilteredRegressor: unknown link index " + std::to_string(link) +
                                  " out of range for " + std::to_string(n) + " links");
    }
  }
  const Eigen::Index np = 10 * n;
  const auto m = static_cast<Eigen::Index>(unknown_.size());
  known_parameters_ = inertial_parameters(model);
  for (int link : unknown_) known_parameters_.segment(10 * link, 10).setZero();
  // Exact discretization of x' = -sigma x + s over one period h:
  //   ZOH input:     x+ = e x + (1 - e)/sigma s_prev
  //   linear input:  x+ = e x + b0 s_prev + b1 s_now,
  //                  b1 = (sigma h - 1 + e) / (sigma^2 h),  b0 = (1 - e)/sigma - b1.
  const double sh = options_.sigma * options_.dt;
  decay_ = std::exp(-sh);
  hold_gain_ = -std::expm1(-sh) / options_.sigma;
  ramp_now_ = (sh + std::expm1(-sh)) / (options_.sigma * options_.sigma * options_.dt);
  ramp_previous_ = hold_gain_ - ramp_now_;
  yp_prev_ = yb_prev_ = lp_yp_ = lp_yb_ = full_ = Eigen::MatrixXd::Zero(n, np);
  tau_prev_ = u_ = known_ = Eigen::VectorXd::Zero(n);
  w_ = Eigen::MatrixXd::Zero(n, 10 * m);
}

void FilteredRegressor::reset() {
  lp_yp_.setZero();
  lp_yb_.setZero();
  tau_prev_.setZero();
  u_.setZero();
  known_.setZero();
  w_.setZero();
  samples_ = 0;
}

void FilteredRegressor::advance(Eigen::MatrixXd& state, const Eigen::MatrixXd& previous,
                                const Eigen::MatrixXd& now) const {
  state = decay_ * state + ramp_previous_ * previous + ramp_now_ * now;
}

void FilteredRegressor::update(const VectorRef& q, const VectorRef& qd, const VectorRef& tau_applied) {
  const auto n = static_cast<Eigen::Index>(model_.dof());
  if (tau_applied.size() != n) {
    throw std::invalid_argument("FilteredRegressor::update: tau has " + std::to_string(tau_applied.size()) +
                                " entries, expected " + std::to_string(n));
  }
  if (!q.allFinite() || !qd.allFinite() || !tau_applied.allFinite()) {
    throw std::invalid_argument("FilteredRegressor::update: non-finite input");
  }
  momentum_regressors(model_, data_, q, qd);
  const Eigen::MatrixXd& yp_now = data_.Y_momentum;
  const Eigen::MatrixXd& yb_now = data_.Y_remainder;
  if (samples_ > 0) {
    advance(lp_yp_, yp_prev_, yp_now);
    advance(lp_yb_, yb_prev_, yb_now);
    u_ = decay_ * u_ + hold_gain_ * tau_prev_;
  }
  yp_prev_ = yp_now;
  yb_prev_ = yb_now;
  tau_prev_ = tau_applied;
  ++samples_;

  full_ = yp_now - options_.sigma * lp_yp_ - lp_yb_;  // (7.56) for every parameter
  for (std::size_t c = 0; c < unknown_.size(); ++c) {
    w_.middleCols(10 * static_cast<Eigen::Index>(c), 10) = full_.middleCols(10 * unknown_[c], 10);
  }
  known_.noalias() = full_ * known_parameters_;
}

}  // namespace ntvarm
