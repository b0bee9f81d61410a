#include "bullet_data.hpp"

#include <cmath>

#include "ntvarm/sim/bullet_arm.hpp"

namespace ntvarm::test {

std::vector<Sample> simulate_bullet(const Model& plant, const TorqueLaw& torque, double duration, double dt,
                                    const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, int substeps,
                                    const MassChange& change) {
  sim::BulletArm arm(plant, dt / substeps);
  arm.set_state(q0, qd0);
  const int steps = static_cast<int>(std::round(duration / dt));
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  bool changed = false;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    if (!changed && t >= change.time - 0.5 * dt) {
      arm.set_link_mass(change.link, change.mass);
      changed = true;
    }
    const sim::JointState s = arm.state();
    const Eigen::VectorXd tau = torque(arm.model(), t, s.q, s.qd);
    out.push_back({t, s.q, s.qd, tau});
    for (int j = 0; j < substeps; ++j) arm.step(tau);
  }
  return out;
}

}  // namespace ntvarm::test
