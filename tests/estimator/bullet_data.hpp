// Data for the estimator tests that the project's dynamics did not make: the arm stepped by Bullet (its
// Featherstone multibody, semi-implicit Euler at dt) under a known torque law.
#pragma once

#include <vector>

#include "arm_data.hpp"

namespace ntvarm::test {

/// Like simulate(), with Bullet as the plant; the torque law sees the state Bullet reports.
std::vector<Sample> simulate_bullet(const Model& plant, const TorqueLaw& torque, double duration, double dt,
                                    const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0);

}  // namespace ntvarm::test
