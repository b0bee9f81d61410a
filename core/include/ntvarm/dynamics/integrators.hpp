// One-step integrators of the analytic rigid-body model under a torque held over the step (zero-order hold).
// These are the reference plants for in-process tests and experiments; the distributed runs use Bullet.
#pragma once

#include <Eigen/Core>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

/// Classical fourth-order Runge-Kutta step of q'' = forward_dynamics(q, qd, tau).
void rk4_step(const Model& model, Data& data, Eigen::VectorXd& q, Eigen::VectorXd& qd, const VectorRef& tau,
              double dt);

/// Semi-implicit (symplectic) Euler: qd += dt q''(q, qd, tau); q += dt qd. This is what Bullet's btMultiBody
/// integrator does, so it is the exact reference for the Bullet plant.
void semi_implicit_euler_step(const Model& model, Data& data, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                              const VectorRef& tau, double dt);

}  // namespace ntvarm
