#include "ntvarm/mrac/relative_degree_one_mrac.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::mrac {

RelativeDegreeOneMrac::RelativeDegreeOneMrac(const RelativeDegreeOneMracParams& params) : params_(params) {
  if (!(std::isfinite(params.filter_pole) && params.filter_pole > 0.0)) {
    throw std::invalid_argument("RelativeDegreeOneMracParams.filter_pole must be finite and > 0 (stable F)");
  }
  if (!(std::isfinite(params.sigma) && params.sigma >= 0.0)) {
    throw std::invalid_argument("RelativeDegreeOneMracParams.sigma must be finite and >= 0");
  }
  if (!std::isfinite(params.m_b))
    throw std::invalid_argument("RelativeDegreeOneMracParams.m_b must be finite");
  if (!params.inverse_alpha.allFinite() || (params.inverse_alpha.array() < 0.0).any()) {
    throw std::invalid_argument("RelativeDegreeOneMracParams.inverse_alpha must be finite and >= 0");
  }
  if (!params.theta_initial.allFinite()) {
    throw std::invalid_argument("RelativeDegreeOneMracParams.theta_initial must be finite");
  }
  if (params.theta_initial(0) == 1.0) {
    throw std::invalid_argument("RelativeDegreeOneMracParams.theta_initial: psi_1 = 1 makes (5.39) singular");
  }
}

Eigen::VectorXd RelativeDegreeOneMrac::initial_state() const {
  Eigen::VectorXd s(7);
  s << 0.0, 0.0, params_.theta_initial;
  if (!params_.with_theta_g) s(6) = 0.0;
  return s;
}

double RelativeDegreeOneMrac::control(double, double y, double r, const Eigen::VectorXd& s) const {
  const double omega_1 = s(0), omega_2 = s(1);
  const double psi_1 = s(2), theta_1 = s(3), theta_2 = s(4), psi_2 = s(5), theta_g = s(6);
  return (theta_1 * omega_1 + theta_2 * omega_2 + psi_2 * y + theta_g * params_.m_b + r) / (1.0 - psi_1);
}

Eigen::VectorXd RelativeDegreeOneMrac::state_rate(double, double y, double e, double u, double,
                                                  const Eigen::VectorXd& s) const {
  Eigen::VectorXd rate(7);
  rate(0) = -params_.filter_pole * s(0) + u;
  rate(1) = -params_.filter_pole * s(1) + y;
  Eigen::Matrix<double, 5, 1> omega_bar;
  omega_bar << u, s(0), s(1), y, params_.m_b;
  rate.tail(5) = -params_.sigma * s.tail(5) - e * params_.inverse_alpha.cwiseProduct(omega_bar);  // (5.51)
  if (!params_.with_theta_g) rate(6) = 0.0;
  return rate;
}

Eigen::VectorXd RelativeDegreeOneMrac::parameters(double, const Eigen::VectorXd& s) const {
  Eigen::VectorXd p(7);
  p << s.tail(5), s(0), s(1);
  return p;
}

}  // namespace ntvarm::mrac
