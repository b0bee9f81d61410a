// One in-process closed loop of a manipulator controller on the two-link arm of Appendix A, for the
// stability maps (no DDS, no Bullet): the analytic plant integrated by RK4 with the torque held over each
// control period, the controller sampled at control_rate, optionally seeing a delayed and noisy state.
//
// Per control step k (t = k h): the controller sees the state of step k - state_delay_steps (the initial
// state while k < state_delay_steps), plus the measurement noise drawn for that step; its torque is applied
// from t to t + h. This is what a lockstep run through wire_node with a state delay of d steps does. The
// error is judged on the true state at every step. A run ends as unstable when |e_i| > divergence_error or
// anything becomes non-finite.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>

#include "ntvarm/control/controller.hpp"

namespace ntvarm::experiments {

enum class DesiredPath {
  step,              // q_d = step_target from t = 0 (6.5.1, 6.5.2), the arm starts at rest at q = 0
  sine,              // q_d = 1 + sin(2 pi f t) (6.5.3, 6.5.4)
  one_minus_cosine,  // q_d = 1 - cos(f pi t) (5.3, 6.5.5, 7.5)
};

/// q_d, q_d', q_d'' of the path at time t (every joint the same), into vectors of the joint count.
void desired_motion(DesiredPath path, double step_target, double frequency, double t, Eigen::VectorXd& q,
                    Eigen::VectorXd& qd, Eigen::VectorXd& qdd);

struct RobotLoopScenario {
  DesiredPath path = DesiredPath::sine;
  double step_target = 0.25 * 3.14159265358979323846;  // [rad]
  double frequency = 0.5;                              // [Hz] as the path's formula uses it
  double duration = 6.0;                               // [s]
  double control_rate = 500.0;                         // [Hz]
  // The plant's RK4 step is h / ceil(h / plant_max_step): the arm's own dynamics under a held torque are
  // smooth, and 0.5 ms RK4 steps integrate them to ~1e-9 rad over these runs.
  double plant_max_step = 5e-4;  // [s]
  int state_delay_steps = 0;     // steps between the plant's state and the controller seeing it
  double noise_amplitude = 0.0;  // uniform on [-a, a] on every q and q' channel [rad], [rad/s]
  std::uint64_t seed = 1;        // of the noise
  double payload_change_time = std::numeric_limits<double>::infinity();  // m2 changes at this time
  double payload_mass_after = 10.0;                                      // [kg]
  double transient_end = 2.0;      // [s] errors before this are not judged
  double divergence_error = 10.0;  // [rad]
};

struct RobotLoopSummary {
  bool stable = true;
  double divergence_time = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd max_abs_error_after_transient;  // per joint; +inf when unstable
  Eigen::VectorXd max_abs_error;                  // per joint, whole run (up to the divergence)
  Eigen::VectorXd rms_error_after_transient;      // per joint; +inf when unstable
  Eigen::VectorXd torque_max;                     // per joint, whole run
  long steps = 0;                                 // control steps run
};

/// Called after each control step with the step index, the state the controller saw (delayed, noisy), the
/// torque it applied; lets a caller run an estimator beside the loop (7.5) and change the controller.
using RobotLoopObserver = std::function<void(long step, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                             const Eigen::VectorXd& tau)>;

/// Runs `controller` (reset here with a cleared adaptation) from rest at q = 0 on
/// builtin_robot("thesis2link"). Throws std::invalid_argument for bad scenario values; a diverging loop is a
/// result (stable = false).
RobotLoopSummary simulate_robot_loop(const RobotLoopScenario& scenario, Controller& controller,
                                     const RobotLoopObserver& observer = {});

}  // namespace ntvarm::experiments
