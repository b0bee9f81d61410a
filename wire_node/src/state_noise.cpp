#include "ntvarm/wire/state_noise.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::wire {

void validate(const NoiseParams& p) {
  if (!std::isfinite(p.q) || p.q < 0.0) throw std::invalid_argument("noise_q must be finite and >= 0");
  if (!std::isfinite(p.qd) || p.qd < 0.0) throw std::invalid_argument("noise_qd must be finite and >= 0");
}

bool add_state_noise(const NoiseParams& p, std::span<double> q, std::span<double> qd, RandomStream& random) {
  if (!p.active()) return false;
  for (double& v : q) v += centered_draw(p.distribution, p.q, random);
  for (double& v : qd) v += centered_draw(p.distribution, p.qd, random);
  return true;
}

}  // namespace ntvarm::wire
