// Argument checks shared by the controllers, so that every one rejects bad input with the same kind of
// message: std::invalid_argument naming the controller and the offending field.
#pragma once

#include <Eigen/Core>
#include <string>

#include "ntvarm/control/controller.hpp"

namespace ntvarm {

/// Checks that q, qd, q_desired, qd_desired, qdd_desired have `dof` finite entries and that time and dt are
/// finite with dt >= 0.
void check_control_input(const ControlInput& input, std::size_t dof, const std::string& controller);

/// Checks the measured part only (q and qd), as reset() needs.
void check_measured_state(const ControlInput& input, std::size_t dof, const std::string& controller);

/// A diagonal gain given as one value (the same for every joint) or one per joint, every value finite and
/// positive; returns the per-joint vector.
Eigen::VectorXd diagonal_gain(const Eigen::VectorXd& gain, Eigen::Index dof, const std::string& controller,
                              const std::string& name);

/// Throws unless `value` is finite (and, with `positive`, > 0; otherwise >= 0).
void check_scalar(double value, const std::string& controller, const std::string& name, bool positive);

}  // namespace ntvarm
