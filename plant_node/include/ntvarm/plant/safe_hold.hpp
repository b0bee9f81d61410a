// What the plant applies by itself when no valid command has arrived for too long.
#pragma once

#include <Eigen/Core>
#include <string>

#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::plant {

enum class HoldMode { gravity_damping, zero_torque };

HoldMode parse_hold_mode(const std::string& name);  // "gravity" / "zero"; throws otherwise

class SafeHold {
 public:
  /// `damping` [N m s/rad] per joint.
  SafeHold(const Model& nominal_model, HoldMode mode, double damping);
  /// Gravity compensation of the nominal model plus joint damping (or zero).
  Eigen::VectorXd torque(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  HoldMode mode() const { return mode_; }

 private:
  Model model_;
  Data data_;
  HoldMode mode_;
  double damping_;
};

}  // namespace ntvarm::plant
