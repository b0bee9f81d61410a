// Classical fourth-order Runge-Kutta step for an ODE x' = f(t, x) with a fixed step.
//
// The adaptive controllers of Chapters 2 and 5 are continuous-time: the plant, the reference model, the
// controller filters and the adaptive law are integrated together as one ODE with this step.
#pragma once

#include <Eigen/Core>

namespace ntvarm::mrac {

/// One RK4 step of size h from (t, x). `f(t, x)` returns dx/dt with the size of x.
template <class Derivative>
Eigen::VectorXd rk4_step(const Derivative& f, double t, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd k1 = f(t, x);
  const Eigen::VectorXd k2 = f(t + 0.5 * h, Eigen::VectorXd(x + 0.5 * h * k1));
  const Eigen::VectorXd k3 = f(t + 0.5 * h, Eigen::VectorXd(x + 0.5 * h * k2));
  const Eigen::VectorXd k4 = f(t + h, Eigen::VectorXd(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace ntvarm::mrac
