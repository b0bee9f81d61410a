// Data for the estimator tests that the project's dynamics did not make: the arm stepped by Bullet (its
// Featherstone multibody, semi-implicit Euler) under a known torque law, sampled every dt.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "arm_data.hpp"

namespace ntvarm::test {

/// A payload change during the run: from `time` on, link `link` has mass `mass` (Bullet's set_link_mass:
/// centre of mass and rotational inertia about it kept).
struct MassChange {
  double time = std::numeric_limits<double>::infinity();
  std::size_t link = 0;
  double mass = 0.0;
};

/// Like simulate(), with Bullet as the plant; the torque law sees the state Bullet reports and the model
/// with Bullet's current mass properties. Each sample's torque is held over `substeps` Bullet steps of
/// dt / substeps: the semi-implicit Euler error of the data, O(dt / substeps), shrinks with them.
std::vector<Sample> simulate_bullet(const Model& plant, const TorqueLaw& torque, double duration, double dt,
                                    const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, int substeps = 1,
                                    const MassChange& change = {});

}  // namespace ntvarm::test
