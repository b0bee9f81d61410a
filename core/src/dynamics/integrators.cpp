#include "ntvarm/dynamics/integrators.hpp"

namespace ntvarm {

void rk4_step(const Model& model, Data& data, Eigen::VectorXd& q, Eigen::VectorXd& qd, const VectorRef& tau,
              double dt) {
  const Eigen::VectorXd q0 = q, v0 = qd;
  const Eigen::VectorXd a1 = forward_dynamics(model, data, q0, v0, tau);
  const Eigen::VectorXd v1 = v0;
  const Eigen::VectorXd q2 = q0 + 0.5 * dt * v1, v2 = v0 + 0.5 * dt * a1;
  const Eigen::VectorXd a2 = forward_dynamics(model, data, q2, v2, tau);
  const Eigen::VectorXd q3 = q0 + 0.5 * dt * v2, v3 = v0 + 0.5 * dt * a2;
  const Eigen::VectorXd a3 = forward_dynamics(model, data, q3, v3, tau);
  const Eigen::VectorXd q4 = q0 + dt * v3, v4 = v0 + dt * a3;
  const Eigen::VectorXd a4 = forward_dynamics(model, data, q4, v4, tau);
  q = q0 + dt / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
  qd = v0 + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

void semi_implicit_euler_step(const Model& model, Data& data, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                              const VectorRef& tau, double dt) {
  qd += dt * forward_dynamics(model, data, q, qd, tau);
  q += dt * qd;
}

}  // namespace ntvarm
