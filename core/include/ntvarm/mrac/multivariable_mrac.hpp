// MRAC of a multivariable plant with full state feedback, y' = -A_p y + B_p (u + g_p), y in R^n, u in R^l,
// following y_m' = -A_m y_m + B_m r under the matching condition (5.15):
//   u = Theta_b u + Theta_a y [+ theta_g] + r = Theta omega + r,  omega = [u; y; (1)]     (2.7), (5.16)
//     implemented as u = (I - Theta_b)^{-1} (Theta_a y + theta_g + r)
//   Theta' + sigma Theta = -(1/alpha) B_m^T P e omega^T,  0.5 (A_m^T P + P A_m) = Q      (2.10), (5.22)
// sigma = 0, alpha = 1 and no bias column give the LTI law (2.7)-(2.10); sigma > 0 with the bias column
// theta_g gives the NTV law (5.16)/(5.22).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "ntvarm/mrac/mrac_run.hpp"
#include "ntvarm/mrac/siso_closed_loop.hpp"

namespace ntvarm::mrac {

/// Solves 0.5 (A^T P + P A) = Q for P (A with eigenvalues in the open right half plane, Q = Q^T > 0).
/// Throws std::invalid_argument for non-square or mismatched sizes, or if the solution is not positive
/// definite.
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// || (I - B_p B_p^+)(A_p - A_m) || + || (I - B_p B_p^+) B_m ||: zero when the matching condition (5.15)
/// holds.
double matching_residual(const Eigen::MatrixXd& A_p, const Eigen::MatrixXd& B_p, const Eigen::MatrixXd& A_m,
                         const Eigen::MatrixXd& B_m);

/// The matching controller (5.17)-(5.18). (Section 2.2 writes Theta_a* = B_p^+ (A_p - A_m), which equals
/// (5.17) only when B_p^+ B_m = I.)
struct MultivariableIdealParameters {
  Eigen::MatrixXd theta_b;  // I - (B_p^+ B_m)^{-1}
  Eigen::MatrixXd theta_a;  // (B_p^+ B_m)^{-1} B_p^+ (A_p - A_m)
  Eigen::VectorXd theta_g;  // -(B_p^+ B_m)^{-1} g_p
};
MultivariableIdealParameters multivariable_ideal_parameters(const Eigen::MatrixXd& A_p,
                                                            const Eigen::MatrixXd& B_p,
                                                            const Eigen::VectorXd& g_p,
                                                            const Eigen::MatrixXd& A_m,
                                                            const Eigen::MatrixXd& B_m);

struct MultivariableMracParams {
  Eigen::MatrixXd A_m;  // n x n, eigenvalues in the right half plane (the model is y_m' = -A_m y_m + B_m r)
  Eigen::MatrixXd B_m;  // n x l
  Eigen::MatrixXd Q;    // n x n, symmetric positive definite
  double sigma = 0.0;
  double alpha = 1.0;
  bool with_bias = false;         // the theta_g column of (5.16)
  Eigen::MatrixXd theta_initial;  // l x (l + n [+ 1]); empty means zero
};

/// Full-state plant y' = derivative(t, y, u).
struct MimoPlant {
  std::string name;
  Eigen::VectorXd initial_state;
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& u)> derivative;
};

class MultivariableMrac {
 public:
  /// Throws std::invalid_argument for inconsistent sizes, sigma < 0, alpha <= 0 or non-finite values.
  explicit MultivariableMrac(MultivariableMracParams params);

  int states() const { return static_cast<int>(params_.A_m.rows()); }
  int inputs() const { return static_cast<int>(params_.B_m.cols()); }
  int regressor_size() const { return inputs() + states() + (params_.with_bias ? 1 : 0); }
  const Eigen::MatrixXd& lyapunov_matrix() const { return P_; }
  const MultivariableMracParams& params() const { return params_; }

  /// Theta (l x regressor_size) from the flat controller state (column-major) and back.
  Eigen::MatrixXd theta(const Eigen::VectorXd& state) const;
  Eigen::VectorXd initial_state() const;
  /// Throws std::runtime_error if I - Theta_b is singular.
  Eigen::VectorXd control(const Eigen::VectorXd& y, const Eigen::VectorXd& r,
                          const Eigen::VectorXd& state) const;
  Eigen::VectorXd state_rate(const Eigen::VectorXd& y, const Eigen::VectorXd& e, const Eigen::VectorXd& u,
                             const Eigen::VectorXd& state) const;

 private:
  MultivariableMracParams params_;
  Eigen::MatrixXd P_;
};

/// Closed loop of a MimoPlant, the model y_m' = -A_m y_m + B_m r(t) (from the controller's params, y_m(0) =
/// initial_model) and the controller, integrated by RK4. Columns: time, y_plant_i, y_model_i, error_i,
/// control_j, reference_j, theta_<row>_<col>.
MracRun simulate_multivariable(const MimoPlant& plant, const MultivariableMrac& controller,
                               const std::function<Eigen::VectorXd(double t)>& reference,
                               const Eigen::VectorXd& initial_model, const SimulationOptions& options,
                               std::string name);

}  // namespace ntvarm::mrac
