// The common interface of every manipulator controller (pure: no I/O, no DDS).
//
// Lifecycle (in the spirit of ros2_control): construct from a Model and a parameter struct (configure),
// reset() with the measured state when the controller becomes active (activate), then update() once per
// control period. Adaptive controllers can export and import their adaptive state (the thesis's
// "training", Section 5.3).
#pragma once

#include <Eigen/Core>
#include <string>

namespace ntvarm {

/// What a controller sees in one control period.
struct ControlInput {
  double time = 0.0;   // simulation time of the sample [s]
  double dt = 0.0;     // control period since the previous update [s] (0 on the first update after reset)
  Eigen::VectorXd q;   // measured joint positions
  Eigen::VectorXd qd;  // measured joint velocities
  Eigen::VectorXd q_desired;
  Eigen::VectorXd qd_desired;
  Eigen::VectorXd qdd_desired;
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// Short type name, for example "pd_gravity".
  virtual std::string type() const = 0;

  /// Forget the time history (filters, integrators) and start from the measured state. Adaptive
  /// parameters are kept unless `clear_adaptation` is true (then they return to their configured initial
  /// value).
  virtual void reset(const ControlInput& measured, bool clear_adaptation) = 0;

  /// One control step; returns the joint torque. Throws std::invalid_argument on wrong sizes.
  virtual Eigen::VectorXd update(const ControlInput& input) = 0;

  /// Adaptive state as a flat vector (empty for a non-adaptive controller) and its restoration.
  /// restore_adaptive_state throws std::invalid_argument if the size is wrong or a value is not finite.
  virtual Eigen::VectorXd adaptive_state() const { return {}; }
  virtual void restore_adaptive_state(const Eigen::VectorXd& state);

  /// A scalar summary for status messages (norm of the adaptive state, 0 when there is none).
  double adaptive_state_norm() const { return adaptive_state().norm(); }

  /// Capability: the law evaluates its model at parameter estimates it is given from outside (the estimator
  /// node's, Chapter 7). A host offers estimates only to a controller that says so.
  virtual bool takes_parameter_estimates() const { return false; }
  /// Whether an estimate of `size` values fits (the law's own sizes, e.g. 10 n or 10 per unknown link).
  virtual bool accepts_estimate_size(Eigen::Index /*size*/) const { return false; }
  /// Applies an estimate; false (the last good one kept, `why` says what was wrong) for one it refuses.
  /// Never throws: a broken estimator must not stop the control loop.
  virtual bool set_parameter_estimate(const Eigen::VectorXd& /*parameters*/, std::string& why) {
    why = type() + " takes no parameter estimates";
    return false;
  }
};

}  // namespace ntvarm
