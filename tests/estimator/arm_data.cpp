#include "arm_data.hpp"

#include <cmath>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/integrators.hpp"

namespace ntvarm::test {

std::vector<Sample> simulate(const Model& plant, const TorqueLaw& torque, double duration, double dt,
                             const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                             const std::function<const Model&(double)>& plant_at) {
  Data data(plant);
  Eigen::VectorXd q = q0, qd = qd0;
  const int steps = static_cast<int>(std::round(duration / dt));
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const Model& model = plant_at ? plant_at(t) : plant;
    const Eigen::VectorXd tau = torque(model, t, q, qd);
    out.push_back({t, q, qd, tau});
    rk4_step(model, data, q, qd, tau, dt);
  }
  return out;
}

Eigen::VectorXd exciting_torque(const Model& model, double t, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qd) {
  Data data(model);
  Eigen::Vector2d r, rd;
  r << 0.8 * std::sin(1.1 * t) + 0.3 * std::sin(3.7 * t + 0.5),
      0.9 * std::sin(1.7 * t + 1.0) + 0.3 * std::sin(5.3 * t);
  rd << 0.88 * std::cos(1.1 * t) + 1.11 * std::cos(3.7 * t + 0.5),
      1.53 * std::cos(1.7 * t + 1.0) + 1.59 * std::cos(5.3 * t);
  Eigen::VectorXd tau = gravity_torque(model, data, q);
  tau += 200.0 * (r - q) + 30.0 * (rd - qd);
  return tau;
}

Eigen::VectorXd planar_zeta(const Model& model, int link) {
  return ParameterSelection::planar(1).select(inertial_parameters(model).segment(10 * link, 10));
}

std::vector<Sample> with_noise(std::vector<Sample> samples, double q_noise, double qd_noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (Sample& s : samples) {
    for (Eigen::Index i = 0; i < s.q.size(); ++i) {
      s.q(i) += q_noise * unit(rng);
      s.qd(i) += qd_noise * unit(rng);
    }
  }
  return samples;
}

}  // namespace ntvarm::test
