// A sampled-data loop for the controller tests: the analytic plant integrated by RK4 with the torque held
// over each step (zero-order hold), the controller sampled at the same period.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/dynamics/integrators.hpp"
#include "ntvarm/trajectory/trajectory.hpp"

namespace ntvarm::test {

struct Sample {
  double t;
  Eigen::VectorXd q, qd, tau;
  TrajectoryPoint desired;
};

struct ClosedLoopOptions {
  double dt = 1e-3;
  double duration = 2.0;
  Eigen::VectorXd q0, qd0;  // default: on the trajectory at t = 0
};

/// Runs the loop and returns one Sample per control period (the state at t_k and the torque applied over
/// [t_k, t_k + dt)). `observe` (optional) is called with every sample as it is produced.
inline std::vector<Sample> run_closed_loop(Controller& controller, const Model& plant,
                                           const Trajectory& trajectory, const ClosedLoopOptions& options,
                                           const std::function<void(const Sample&)>& observe = {}) {
  Data data(plant);
  const TrajectoryPoint start = trajectory.at(0.0);
  Eigen::VectorXd q = options.q0.size() ? options.q0 : start.q;
  Eigen::VectorXd qd = options.qd0.size() ? options.qd0 : start.qd;
  ControlInput in;
  in.q = q;
  in.qd = qd;
  controller.reset(in, false);
  std::vector<Sample> samples;
  const int steps = static_cast<int>(options.duration / options.dt + 0.5);
  samples.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * options.dt;
    const TrajectoryPoint desired = trajectory.at(t);
    in.time = t;
    in.dt = k == 0 ? 0.0 : options.dt;
    in.q = q;
    in.qd = qd;
    in.q_desired = desired.q;
    in.qd_desired = desired.qd;
    in.qdd_desired = desired.qdd;
    const Eigen::VectorXd tau = controller.update(in);
    samples.push_back({t, q, qd, tau, desired});
    if (observe) observe(samples.back());
    if (k < steps) rk4_step(plant, data, q, qd, tau, options.dt);
  }
  return samples;
}

/// max over samples with t >= from of |q_i - q_d,i| (infinity norm over joints).
inline double max_error(const std::vector<Sample>& s, double from) {
  double m = 0.0;
  for (const auto& x : s) {
    if (x.t >= from) m = std::max(m, (x.q - x.desired.q).cwiseAbs().maxCoeff());
  }
  return m;
}

inline double max_torque(const std::vector<Sample>& s, double from = 0.0) {
  double m = 0.0;
  for (const auto& x : s) {
    if (x.t >= from) m = std::max(m, x.tau.cwiseAbs().maxCoeff());
  }
  return m;
}

}  // namespace ntvarm::test
