#include "ntvarm/dynamics/filtered_regressor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "momentum_split.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

// Filter state advance x <- e x + b0 s_prev + b1 s_now (element-wise, any Eigen matrix or vector).
template <class M>
void advance(M& state, const M& previous, const M& now, double decay, double ramp_previous, double ramp_now) {
  state = decay * state + ramp_previous * previous + ramp_now * now;
}

}  // namespace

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
  yp_now_ = yb_now_ = yp_prev_ = yb_prev_ = lp_yp_ = lp_yb_ = w_ = Eigen::MatrixXd::Zero(n, 10 * m);
  p_now_ = b_now_ = p_prev_ = b_prev_ = lp_p_ = lp_b_ = Eigen::VectorXd::Zero(n);
  tau_prev_ = u_ = known_ = Eigen::VectorXd::Zero(n);
}

void FilteredRegressor::reset() {
  lp_yp_.setZero();
  lp_yb_.setZero();
  lp_p_.setZero();
  lp_b_.setZero();
  tau_prev_.setZero();
  u_.setZero();
  known_.setZero();
  w_.setZero();
  samples_ = 0;
}

void FilteredRegressor::update(const VectorRef& q, const VectorRef& qd, const VectorRef& tau_applied) {
  const auto n = static_cast<Eigen::Index>(model_.dof());
  if (tau_applied.size() != n) {
    throw std::invalid_argument("FilteredRegressor::update: tau has " + std::to_string(tau_applied.size()) +
                                " entries, expected " + std::to_string(n));
  }
  detail::check_size(model_, q, "q");
  detail::check_size(model_, qd, "qd");
  if (!q.allFinite() || !qd.allFinite() || !tau_applied.allFinite()) {
    throw std::invalid_argument("FilteredRegressor::update: non-finite input");
  }
  detail::link_velocities(model_, data_, q, qd);
  yp_now_.setZero();  // the rows outboard of each unknown link stay zero
  yb_now_.setZero();
  detail::momentum_regressor_blocks(model_, data_, qd.data(), unknown_.data(), unknown_.size(),
                                    yp_now_.data(), yb_now_.data());
  detail::momentum_and_remainder(model_, data_, known_parameters_.data(), p_now_.data(), b_now_.data());
  if (samples_ > 0) {
    advance(lp_yp_, yp_prev_, yp_now_, decay_, ramp_previous_, ramp_now_);
    advance(lp_yb_, yb_prev_, yb_now_, decay_, ramp_previous_, ramp_now_);
    advance(lp_p_, p_prev_, p_now_, decay_, ramp_previous_, ramp_now_);
    advance(lp_b_, b_prev_, b_now_, decay_, ramp_previous_, ramp_now_);
    u_ = decay_ * u_ + hold_gain_ * tau_prev_;
  }
  tau_prev_ = tau_applied;
  ++samples_;

  w_ = yp_now_ - options_.sigma * lp_yp_ - lp_yb_;   // (7.56) for the unknown links' parameters
  known_ = p_now_ - options_.sigma * lp_p_ - lp_b_;  // (7.56) times the known parameters
  // This sample is the next one's previous (swapping exchanges the buffers, it copies nothing).
  yp_prev_.swap(yp_now_);
  yb_prev_.swap(yb_now_);
  p_prev_.swap(p_now_);
  b_prev_.swap(b_now_);
}

}  // namespace ntvarm
