// MRAC of a second-order LTV plant of relative degree 1, A(s,t) y = B(s,t) u with B of known positive sign
// (Section 5.4, n = 2, filter F(s) = s + lambda):
//   omega_1 = F^{-1} u,  omega_2 = F^{-1} y
//   u = psi_1 u + theta_1 omega_1 + theta_2 omega_2 + psi_2 y + theta_g m_b + r         (5.39), (5.48),
//   (5.49)
//     implemented as u = (theta_1 omega_1 + theta_2 omega_2 + psi_2 y + theta_g m_b + r) / (1 - psi_1)
//   theta_bar' = -sigma theta_bar - (e / alpha_i) omega_bar,                              (5.51)
//   theta_bar = [psi_1, theta_1, theta_2, psi_2, theta_g],  omega_bar = [u, omega_1, omega_2, y, m_b].
// The thesis replaces the normalizing signal m_b by 1 and uses a separate 1/alpha per component.
// Without theta_g (with_theta_g = false) the last component is held at 0 and not adapted (Fig. 5.8).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace ntvarm::mrac {

struct RelativeDegreeOneMracParams {
  double filter_pole = 1.0;  // lambda in F(s) = s + lambda
  double sigma = 1.0;        // leakage, the same for every component
  double m_b = 1.0;          // normalizing signal of theta_g (1 in the thesis's experiment)
  // 1/alpha per component [psi_1, theta_1, theta_2, psi_2, theta_g] (Section 5.4 experiment).
  Eigen::Matrix<double, 5, 1> inverse_alpha =
      (Eigen::Matrix<double, 5, 1>() << 0.01, 100, 100, 100, 500).finished();
  // psi_1(0) = -100 so that 1/(1 - psi_1) is small at the start; the rest start at 0.
  Eigen::Matrix<double, 5, 1> theta_initial = (Eigen::Matrix<double, 5, 1>() << -100, 0, 0, 0, 0).finished();
  bool with_theta_g = true;
};

/// Controller state: [omega_1, omega_2, psi_1, theta_1, theta_2, psi_2, theta_g].
class RelativeDegreeOneMrac {
 public:
  /// Throws std::invalid_argument for a non-positive filter pole, negative sigma, negative 1/alpha,
  /// non-finite values or psi_1(0) = 1.
  explicit RelativeDegreeOneMrac(const RelativeDegreeOneMracParams& params);

  Eigen::VectorXd initial_state() const;
  double control(double t, double y, double r, const Eigen::VectorXd& state) const;
  Eigen::VectorXd state_rate(double t, double y, double e, double u, double r,
                             const Eigen::VectorXd& state) const;
  std::vector<std::string> parameter_names() const {
    return {"psi_1", "theta_1", "theta_2", "psi_2", "theta_g", "omega_1", "omega_2"};
  }
  /// [psi_1, theta_1, theta_2, psi_2, theta_g, omega_1, omega_2].
  Eigen::VectorXd parameters(double y, const Eigen::VectorXd& state) const;

 private:
  RelativeDegreeOneMracParams params_;
};

}  // namespace ntvarm::mrac
