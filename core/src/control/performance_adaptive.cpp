#include "ntvarm/control/performance_adaptive.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "ntvarm/control/controller_registry.hpp"

namespace ntvarm {
namespace {

std::string where(const std::string& what) { return "performance_adaptive: " + what; }

bool symmetric_positive_definite(const Eigen::MatrixXd& X) {
  if (X.rows() != X.cols() || !X.allFinite()) return false;
  if ((X - X.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + X.cwiseAbs().maxCoeff())) return false;
  Eigen::LLT<Eigen::MatrixXd> llt(X);
  return llt.info() == Eigen::Success;
}

void check_weight(const AdaptationWeight& w, const std::string& name) {
  if (!(std::isfinite(w.steady) && w.steady > 0.0) || !(std::isfinite(w.transient) && w.transient >= 0.0) ||
      !(std::isfinite(w.time_constant) && w.time_constant > 0.0)) {
    throw std::invalid_argument(where(name + " needs alpha_0 > 0, alpha_1 >= 0 and T > 0 (finite)"));
  }
}

void check_vector(const Eigen::VectorXd& v, std::size_t n, const std::string& name) {
  if (static_cast<std::size_t>(v.size()) != n) {
    throw std::invalid_argument(
        where(name + " has size " + std::to_string(v.size()) + ", expected " + std::to_string(n)));
  }
  if (!v.allFinite()) throw std::invalid_argument(where(name + " is not finite"));
}

}  // namespace

double AdaptationWeight::value(double t) const {
  return transient == 0.0 ? steady : steady + transient * std::exp(-t / time_constant);
}

double AdaptationWeight::derivative(double t) const {
  return transient == 0.0 ? 0.0 : -transient / time_constant * std::exp(-t / time_constant);
}

PerformanceAdaptiveSignals performance_adaptive_signals(const ControlInput& input,
                                                        const Eigen::MatrixXd& Lambda) {
  const std::size_t n = static_cast<std::size_t>(Lambda.rows());
  check_vector(input.q, n, "q");
  check_vector(input.qd, n, "qd");
  check_vector(input.q_desired, n, "q_desired");
  check_vector(input.qd_desired, n, "qd_desired");
  check_vector(input.qdd_desired, n, "qdd_desired");
  PerformanceAdaptiveSignals sig;
  sig.e = input.q - input.q_desired;
  sig.e_dot = input.qd - input.qd_desired;
  sig.s = sig.e_dot + Lambda * sig.e;
  sig.psi = input.qd_desired - Lambda * sig.e;
  sig.psi_dot = input.qdd_desired - Lambda * sig.e_dot;
  const Eigen::Index m = static_cast<Eigen::Index>(n);
  sig.zeta.resize(m + m * m + 1);
  sig.zeta.head(m) = sig.psi_dot;
  for (Eigen::Index j = 0; j < m; ++j) sig.zeta.segment(m + j * m, m) = input.qd(j) * sig.psi;  // (6.11)
  sig.zeta(m + m * m) = 1.0;
  return sig;
}

PerformanceAdaptive::PerformanceAdaptive(const Model& model, PerformanceAdaptiveParams params)
    : PerformanceAdaptive(model.dof(), std::move(params)) {}

PerformanceAdaptive::PerformanceAdaptive(std::size_t dof, PerformanceAdaptiveParams params)
    : dof_(dof), params_(std::move(params)) {
  if (dof_ == 0) throw std::invalid_argument(where("dof must be positive"));
  const Eigen::Index n = static_cast<Eigen::Index>(dof_);
  if (params_.K.size() == 0) params_.K = 30.0 * Eigen::MatrixXd::Identity(n, n);
  if (params_.Lambda.size() == 0) params_.Lambda = 20.0 * Eigen::MatrixXd::Identity(n, n);
  if (params_.K.rows() != n || !symmetric_positive_definite(params_.K)) {
    throw std::invalid_argument(where("K must be a symmetric positive definite " + std::to_string(n) + "x" +
                                      std::to_string(n) + " matrix"));
  }
  if (params_.Lambda.rows() != n || !symmetric_positive_definite(params_.Lambda)) {
    throw std::invalid_argument(where("Lambda must be a symmetric positive definite " + std::to_string(n) +
                                      "x" + std::to_string(n) + " matrix"));
  }
  check_weight(params_.alpha_m, "alpha_m");
  check_weight(params_.alpha_v, "alpha_v");
  check_weight(params_.alpha_g, "alpha_g");
  if (!(std::isfinite(params_.sigma_0) && params_.sigma_0 >= 0.0 && std::isfinite(params_.sigma_1) &&
        params_.sigma_1 >= 0.0)) {
    throw std::invalid_argument(where("sigma_0 and sigma_1 must be finite and >= 0"));
  }
  if (!(params_.zeta_reference > 0.0)) throw std::invalid_argument(where("zeta_reference must be > 0"));
  if (!(params_.torque_limit > 0.0)) throw std::invalid_argument(where("torque_limit must be > 0"));
  const Eigen::Index cols = n + n * n + 1;
  if (params_.initial_A.size() == 0) params_.initial_A = Eigen::MatrixXd::Zero(n, cols);
  if (params_.initial_A.rows() != n || params_.initial_A.cols() != cols || !params_.initial_A.allFinite()) {
    throw std::invalid_argument(
        where("initial_A must be a finite " + std::to_string(n) + "x" + std::to_string(cols) + " matrix"));
  }
  to_string(params_.integration);  // rejects an out-of-range enum value
  A_ = params_.initial_A;
  last_unclamped_torque_ = Eigen::VectorXd::Zero(n);
}

Eigen::VectorXd PerformanceAdaptive::alpha_diagonal(double t) const {
  const Eigen::Index n = static_cast<Eigen::Index>(dof_);
  Eigen::VectorXd a(n + n * n + 1);
  a.head(n).setConstant(params_.alpha_m.value(t));
  a.segment(n, n * n).setConstant(params_.alpha_v.value(t));
  a(n + n * n) = params_.alpha_g.value(t);
  return a;
}

void PerformanceAdaptive::reset(const ControlInput& measured, bool clear_adaptation) {
  check_vector(measured.q, dof_, "q");
  check_vector(measured.qd, dof_, "qd");
  if (!std::isfinite(measured.time)) throw std::invalid_argument(where("time is not finite"));
  if (clear_adaptation) A_ = params_.initial_A;
  started_ = false;
  elapsed_ = 0.0;
  last_ = {};
  last_unclamped_torque_.setZero();
}

void PerformanceAdaptive::check_input(const ControlInput& input) const {
  if (!std::isfinite(input.time)) throw std::invalid_argument(where("time is not finite"));
  if (!(std::isfinite(input.dt) && input.dt >= 0.0)) {
    throw std::invalid_argument(where("dt must be finite and >= 0"));
  }
}

void PerformanceAdaptive::integrate_law(double h, const PerformanceAdaptiveSignals& sig, double sigma,
                                        double t) {
  // Gradient term s zeta^T alpha^-1, with alpha diagonal per column (Section 6.4), optionally normalized.
  Eigen::RowVectorXd weighted = sig.zeta.transpose().cwiseQuotient(alpha_diagonal(t).transpose());
  if (std::isfinite(params_.zeta_reference)) {
    weighted /= 1.0 + sig.zeta.squaredNorm() / (params_.zeta_reference * params_.zeta_reference);
  }
  step_leaky_law(params_.integration, h, sigma, -sig.s * weighted, A_);
}

Eigen::VectorXd PerformanceAdaptive::update(const ControlInput& input) {
  check_input(input);
  PerformanceAdaptiveSignals sig = performance_adaptive_signals(input, params_.Lambda);
  const double sigma = params_.sigma_0 + params_.sigma_1 * input.qd.norm();  // (6.13), on q'_n with noise

  if (!started_) {
    started_ = true;
    start_time_ = input.time;
    elapsed_ = 0.0;
  } else if (input.dt > 0.0) {
    if (!(input.time > last_time_)) {
      throw std::invalid_argument(where("time did not advance although dt > 0"));
    }
    elapsed_ = input.time - start_time_;
    if (uses_previous_sample(params_.integration)) {
      integrate_law(input.dt, last_, last_sigma_, last_elapsed_);
    } else {
      integrate_law(input.dt, sig, sigma, elapsed_);
    }
    if (!A_.allFinite()) {
      throw std::runtime_error(where("adaptive matrix became non-finite (the closed loop diverged)"));
    }
  }
  last_time_ = input.time;

  last_unclamped_torque_ = -params_.K * sig.s + A_ * sig.zeta;  // (6.12)
  last_ = std::move(sig);
  last_sigma_ = sigma;
  last_elapsed_ = elapsed_;
  const double limit = params_.torque_limit;
  return std::isfinite(limit) ? Eigen::VectorXd(last_unclamped_torque_.cwiseMax(-limit).cwiseMin(limit))
                              : last_unclamped_torque_;
}

Eigen::VectorXd PerformanceAdaptive::adaptive_state() const {
  return Eigen::Map<const Eigen::VectorXd>(A_.data(), A_.size());
}

void PerformanceAdaptive::restore_adaptive_state(const Eigen::VectorXd& state) {
  if (state.size() != A_.size()) {
    throw std::invalid_argument(where("adaptive state has size " + std::to_string(state.size()) +
                                      ", expected " + std::to_string(A_.size()) + " (n x (n + n^2 + 1))"));
  }
  if (!state.allFinite()) throw std::invalid_argument(where("adaptive state is not finite"));
  A_ = Eigen::Map<const Eigen::MatrixXd>(state.data(), A_.rows(), A_.cols());
}

NTVARM_REGISTER_CONTROLLER(performance_adaptive) {
  return make_registration<PerformanceAdaptiveParams>(
      "performance_adaptive", "the thesis's performance-based adaptive law, model-free (6.11-6.13)",
      {.adaptive_state = true, .uses_model = false}, [](const Model& m, const PerformanceAdaptiveParams& p) {
        return std::make_unique<PerformanceAdaptive>(m, p);
      });
}

}  // namespace ntvarm
