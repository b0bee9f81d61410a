#include "bullet_data.hpp"

#include <cmath>

#include "ntvarm/sim/bullet_arm.hpp"

namespace ntvarm::test {

std::vector<Sample> simulate_bullet(const Model& plant, const TorqueLaw& torque, double duration, double dt,
                                    const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0) {
  sim::BulletArm arm(plant, dt);
  arm.set_state(q0, qd0);
  const int steps = static_cast<int>(std::round(duration / dt));
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const sim::JointState s = arm.state();
    const Eigen::VectorXd tau = torque(plant, t, s.q, s.qd);
    out.push_back({t, s.q, s.qd, tau});
    arm.step(tau);
  }
  return out;
}

}  // namespace ntvarm::test
