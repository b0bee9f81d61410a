#include "ntvarm/mrac/multivariable_mrac.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ntvarm/mrac/rk4.hpp"

namespace ntvarm::mrac {

namespace {

Eigen::MatrixXd pseudo_inverse_full_column_rank(const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd gram = B.transpose() * B;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(gram);
  if (!lu.isInvertible()) throw std::invalid_argument("B_p must have full column rank");
  return lu.inverse() * B.transpose();
}

}  // namespace

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || Q.rows() != n || Q.cols() != n || n == 0) {
    throw std::invalid_argument("solve_lyapunov: A and Q must be square of the same non-zero size");
  }
  if (!A.allFinite() || !Q.allFinite()) throw std::invalid_argument("solve_lyapunov: non-finite entries");
  // vec(A^T P + P A) = (I kron A^T + A^T kron I) vec(P) = vec(2Q); n is small here (n^2 unknowns).
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n) += I(i, j) * A.transpose();
      K.block(i * n, j * n, n, n) += A(j, i) * I;
    }
  }
  const Eigen::MatrixXd twice_q = 2.0 * Q;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  if (!lu.isInvertible()) throw std::invalid_argument("solve_lyapunov: A and -A share an eigenvalue");
  const Eigen::VectorXd p = lu.solve(Eigen::Map<const Eigen::VectorXd>(twice_q.data(), n * n));
  Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
  P = 0.5 * (P + P.transpose());
  if (Eigen::LLT<Eigen::MatrixXd>(P).info() != Eigen::Success) {
    throw std::invalid_argument("solve_lyapunov: P is not positive definite (is -A_m Hurwitz and Q > 0?)");
  }
  return P;
}

double matching_residual(const Eigen::MatrixXd& A_p, const Eigen::MatrixXd& B_p, const Eigen::MatrixXd& A_m,
                         const Eigen::MatrixXd& B_m) {
  const Eigen::Index n = A_p.rows();
  const Eigen::MatrixXd projector =
      Eigen::MatrixXd::Identity(n, n) - B_p * pseudo_inverse_full_column_rank(B_p);
  return (projector * (A_p - A_m)).norm() + (projector * B_m).norm();
}

MultivariableIdealParameters multivariable_ideal_parameters(const Eigen::MatrixXd& A_p,
                                                            const Eigen::MatrixXd& B_p,
                                                            const Eigen::VectorXd& g_p,
                                                            const Eigen::MatrixXd& A_m,
                                                            const Eigen::MatrixXd& B_m) {
  if (A_p.rows() != A_m.rows() || B_p.rows() != A_p.rows() || B_p.cols() != B_m.cols() ||
      g_p.size() != B_p.cols()) {
    throw std::invalid_argument("multivariable_ideal_parameters: inconsistent sizes");
  }
  const Eigen::MatrixXd B_p_pinv = pseudo_inverse_full_column_rank(B_p);
  Eigen::FullPivLU<Eigen::MatrixXd> gain(B_p_pinv * B_m);
  if (!gain.isInvertible())
    throw std::invalid_argument("multivariable_ideal_parameters: B_p^+ B_m is singular");
  const Eigen::MatrixXd gain_inverse = gain.inverse();
  const Eigen::Index l = B_p.cols();
  return {Eigen::MatrixXd::Identity(l, l) - gain_inverse, gain_inverse * B_p_pinv * (A_p - A_m),
          -gain_inverse * g_p};
}

MultivariableMrac::MultivariableMrac(MultivariableMracParams params) : params_(std::move(params)) {
  const Eigen::Index n = params_.A_m.rows();
  const Eigen::Index l = params_.B_m.cols();
  if (params_.A_m.cols() != n || params_.B_m.rows() != n || l == 0 || l > n) {
    throw std::invalid_argument("MultivariableMracParams: A_m must be n x n and B_m n x l with 0 < l <= n");
  }
  if (!params_.B_m.allFinite())
    throw std::invalid_argument("MultivariableMracParams.B_m: non-finite entries");
  if (!(std::isfinite(params_.sigma) && params_.sigma >= 0.0)) {
    throw std::invalid_argument("MultivariableMracParams.sigma must be finite and >= 0");
  }
  if (!(std::isfinite(params_.alpha) && params_.alpha > 0.0)) {
    throw std::invalid_argument("MultivariableMracParams.alpha must be finite and > 0");
  }
  if (params_.theta_initial.size() == 0) params_.theta_initial = Eigen::MatrixXd::Zero(l, regressor_size());
  if (params_.theta_initial.rows() != l || params_.theta_initial.cols() != regressor_size() ||
      !params_.theta_initial.allFinite()) {
    throw std::invalid_argument("MultivariableMracParams.theta_initial must be finite, l x (l + n [+ 1])");
  }
  P_ = solve_lyapunov(params_.A_m, params_.Q);
}

Eigen::MatrixXd MultivariableMrac::theta(const Eigen::VectorXd& state) const {
  return Eigen::Map<const Eigen::MatrixXd>(state.data(), inputs(), regressor_size());
}

Eigen::VectorXd MultivariableMrac::initial_state() const {
  return Eigen::Map<const Eigen::VectorXd>(params_.theta_initial.data(), params_.theta_initial.size());
}

Eigen::VectorXd MultivariableMrac::control(const Eigen::VectorXd& y, const Eigen::VectorXd& r,
                                           const Eigen::VectorXd& state) const {
  const int l = inputs(), n = states();
  const Eigen::MatrixXd T = theta(state);
  Eigen::VectorXd rhs = T.middleCols(l, n) * y + r;
  if (params_.with_bias) rhs += T.col(l + n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(l, l) - T.leftCols(l));
  if (!lu.isInvertible()) throw std::runtime_error("MultivariableMrac: I - Theta_b is singular");
  return lu.solve(rhs);  // (5.16) solved for u
}

Eigen::VectorXd MultivariableMrac::state_rate(const Eigen::VectorXd& y, const Eigen::VectorXd& e,
                                              const Eigen::VectorXd& u, const Eigen::VectorXd& state) const {
  Eigen::VectorXd omega(regressor_size());
  omega.head(inputs()) = u;
  omega.segment(inputs(), states()) = y;
  if (params_.with_bias) omega(regressor_size() - 1) = 1.0;
  const Eigen::MatrixXd rate = -params_.sigma * theta(state) -
                               (1.0 / params_.alpha) * params_.B_m.transpose() * P_ * e * omega.transpose();
  return Eigen::Map<const Eigen::VectorXd>(rate.data(), rate.size());  // (5.22)
}

MracRun simulate_multivariable(const MimoPlant& plant, const MultivariableMrac& controller,
                               const std::function<Eigen::VectorXd(double t)>& reference,
                               const Eigen::VectorXd& initial_model, const SimulationOptions& options,
                               std::string name) {
  validate(options);
  const int n = controller.states(), l = controller.inputs();
  if (!plant.derivative || plant.initial_state.size() != n || !plant.initial_state.allFinite()) {
    throw std::invalid_argument("simulate_multivariable: plant '" + plant.name +
                                "' needs a derivative and a finite initial state of size n");
  }
  if (!reference || reference(0.0).size() != l) {
    throw std::invalid_argument("simulate_multivariable: reference must be set and return l values");
  }
  if (plant.derivative(0.0, plant.initial_state, Eigen::VectorXd::Zero(l)).size() != n) {
    throw std::invalid_argument("simulate_multivariable: plant '" + plant.name +
                                "' derivative must return n values");
  }
  if (initial_model.size() != n || !initial_model.allFinite()) {
    throw std::invalid_argument("simulate_multivariable: initial_model must be finite of size n");
  }
  const Eigen::MatrixXd& A_m = controller.params().A_m;
  const Eigen::MatrixXd& B_m = controller.params().B_m;
  const Eigen::Index nc = controller.initial_state().size();

  Eigen::VectorXd z(2 * n + nc);
  z << plant.initial_state, initial_model, controller.initial_state();
  auto derivative = [&](double t, const Eigen::VectorXd& x) {
    const Eigen::VectorXd y = x.head(n), ym = x.segment(n, n), s = x.tail(nc);
    const Eigen::VectorXd r = reference(t);
    const Eigen::VectorXd u = controller.control(y, r, s);
    Eigen::VectorXd dz(x.size());
    dz.head(n) = plant.derivative(t, y, u);
    dz.segment(n, n) = -A_m * ym + B_m * r;
    dz.tail(nc) = controller.state_rate(y, y - ym, u, s);
    return dz;
  };

  MracRun run;
  run.name = std::move(name);
  run.column_names.push_back("time");
  for (const char* prefix : {"y_plant_", "y_model_", "error_"}) {
    for (int i = 0; i < n; ++i) run.column_names.push_back(prefix + std::to_string(i));
  }
  for (const char* prefix : {"control_", "reference_"}) {
    for (int j = 0; j < l; ++j) run.column_names.push_back(prefix + std::to_string(j));
  }
  for (int c = 0; c < controller.regressor_size(); ++c) {
    for (int row = 0; row < l; ++row) {
      run.column_names.push_back("theta_" + std::to_string(row) + "_" + std::to_string(c));
    }
  }
  run.columns.resize(run.column_names.size());
  auto record = [&](double t, const Eigen::VectorXd& x) {
    const Eigen::VectorXd y = x.head(n), ym = x.segment(n, n), s = x.tail(nc);
    const Eigen::VectorXd r = reference(t);
    const Eigen::VectorXd u = controller.control(y, r, s);
    std::size_t c = 0;
    run.columns[c++].push_back(t);
    for (const Eigen::VectorXd& v : {y, ym, Eigen::VectorXd(y - ym), u, r, s}) {
      for (Eigen::Index i = 0; i < v.size(); ++i) run.columns[c++].push_back(v(i));
    }
  };

  record(0.0, z);
  const long steps = std::lround(options.duration / options.step);
  for (long k = 0; k < steps; ++k) {
    z = rk4_step(derivative, static_cast<double>(k) * options.step, z, options.step);
    const double t_next = static_cast<double>(k + 1) * options.step;
    if (!z.allFinite() || z.cwiseAbs().maxCoeff() > options.divergence_limit) {
      run.summary.diverged = true;
      run.summary.divergence_time = t_next;
      break;
    }
    if ((k + 1) % options.record_every == 0) record(t_next, z);
  }
  return run;
}

}  // namespace ntvarm::mrac
