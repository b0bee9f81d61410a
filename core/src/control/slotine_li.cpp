#include "ntvarm/control/slotine_li.hpp"

#include <stdexcept>

#include "ntvarm/control/checks.hpp"
#include "ntvarm/control/controller_registry.hpp"

namespace ntvarm {

namespace {

Eigen::VectorXd parameter_gain(const Eigen::VectorXd& gamma, Eigen::Index size) {
  if (gamma.size() != 1 && gamma.size() != size) {
    throw std::invalid_argument("slotine_li: gamma has " + std::to_string(gamma.size()) +
                                " entries, expected 1 or " + std::to_string(size));
  }
  if (!gamma.allFinite() || (gamma.array() <= 0.0).any()) {
    throw std::invalid_argument("slotine_li: gamma must be finite and positive");
  }
  return gamma.size() == 1 ? Eigen::VectorXd::Constant(size, gamma(0)) : gamma;
}

}  // namespace

SlotineLi::SlotineLi(const Model& model, const SlotineLiParams& params)
    : model_(model),
      data_(model_),
      regressor_(model_),
      sigma_(params.sigma),
      nu_(params.nu),
      integration_(params.integration) {
  const std::string name = "slotine_li";
  const auto n = static_cast<Eigen::Index>(model_.dof());
  const Eigen::Index np = kParametersPerLink * n;
  lambda_ = diagonal_gain(params.lambda, n, name, "lambda");
  k_ = diagonal_gain(params.k, n, name, "k");
  gamma_ = parameter_gain(params.gamma, np);
  check_scalar(sigma_, name, "sigma", false);
  check_scalar(nu_, name, "nu", false);
  if (params.initial_parameters.size() == 0) {
    prior_ = inertial_parameters(model_);
  } else {
    if (params.initial_parameters.size() != np) {
      throw std::invalid_argument(name + ": initial_parameters has " +
                                  std::to_string(params.initial_parameters.size()) + " entries, expected " +
                                  std::to_string(np));
    }
    if (!params.initial_parameters.allFinite())
      throw std::invalid_argument(name + ": initial_parameters not finite");
    prior_ = params.initial_parameters;
  }
  estimate_ = prior_;
  to_string(integration_);  // rejects an out-of-range enum value
}

void SlotineLi::reset(const ControlInput& measured, bool clear_adaptation) {
  check_measured_state(measured, model_.dof(), type());
  if (clear_adaptation) estimate_ = prior_;
  has_previous_ = false;
}

Eigen::VectorXd SlotineLi::update(const ControlInput& in) {
  check_control_input(in, model_.dof(), type());
  const Eigen::VectorXd e = in.q - in.q_desired;
  const Eigen::VectorXd ed = in.qd - in.qd_desired;
  const Eigen::VectorXd s = ed + lambda_.cwiseProduct(e);
  const Eigen::VectorXd v_r = in.qd_desired - lambda_.cwiseProduct(e);
  const Eigen::VectorXd a_r = in.qdd_desired - lambda_.cwiseProduct(ed);
  const Eigen::MatrixXd& y = regressor_.compute(model_, data_, in.q, in.qd, v_r, a_r);
  Eigen::VectorXd leak = (sigma_ + nu_ * s.norm()) * gamma_;
  Eigen::VectorXd forcing = -gamma_.cwiseProduct(y.transpose() * s);  // (4.17)
  if (in.dt > 0.0 && (!uses_previous_sample(integration_) || has_previous_)) {
    const bool previous = uses_previous_sample(integration_);
    Eigen::VectorXd deviation = estimate_ - prior_;
    step_leaky_law(integration_, in.dt, previous ? previous_leak_ : leak,
                   previous ? previous_forcing_ : forcing, deviation);
    estimate_ = prior_ + deviation;
  }
  previous_leak_ = std::move(leak);
  previous_forcing_ = std::move(forcing);
  has_previous_ = true;
  return -k_.cwiseProduct(s) + y * estimate_;
}

void SlotineLi::restore_adaptive_state(const Eigen::VectorXd& state) {
  if (state.size() != estimate_.size()) {
    throw std::invalid_argument(type() + ": adaptive state has " + std::to_string(state.size()) +
                                " entries, expected " + std::to_string(estimate_.size()));
  }
  if (!state.allFinite()) throw std::invalid_argument(type() + ": adaptive state is not finite");
  estimate_ = state;
}

NTVARM_REGISTER_CONTROLLER(slotine_li) {
  return make_registration<SlotineLiParams>(
      "slotine_li", "Slotine-Li adaptive law on the inertial parameters (4.16-4.17)",
      {.adaptive_state = true, .uses_model = true},
      [](const Model& m, const SlotineLiParams& p) { return std::make_unique<SlotineLi>(m, p); });
}

}  // namespace ntvarm
