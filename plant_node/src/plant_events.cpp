#include "ntvarm/plant/plant_events.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::plant {

Eigen::VectorXd PlantEvents::disturbance(double t, Eigen::Index n) const {
  Eigen::VectorXd tau(n);
  disturbance_into(t, tau);
  return tau;
}

void PlantEvents::disturbance_into(double t, Eigen::Ref<Eigen::VectorXd> tau) const {
  tau.setZero();
  for (const Disturbance& d : disturbances) {
    if (t < d.start || t >= d.stop) continue;
    const double shape = d.frequency > 0.0 ? std::sin(2.0 * M_PI * d.frequency * (t - d.start)) : 1.0;
    tau += shape * d.amplitude;
  }
}

void PlantEvents::validate(std::size_t dof) const {
  for (const PayloadChange& p : payload_changes) {
    if (p.link < 0 || static_cast<std::size_t>(p.link) >= dof) {
      throw std::invalid_argument("payload change: link " + std::to_string(p.link) +
                                  " out of range (robot has " + std::to_string(dof) + " links)");
    }
    if (!(p.mass > 0.0) || !std::isfinite(p.mass))
      throw std::invalid_argument("payload change: mass must be > 0");
    if (!std::isfinite(p.time)) throw std::invalid_argument("payload change: time must be finite");
  }
  for (const Disturbance& d : disturbances) {
    if (d.amplitude.size() != static_cast<Eigen::Index>(dof) || !d.amplitude.allFinite()) {
      throw std::invalid_argument("disturbance: amplitude needs " + std::to_string(dof) + " finite values");
    }
    if (!(d.stop > d.start) || !(d.frequency >= 0.0)) {
      throw std::invalid_argument("disturbance: needs start < stop and frequency >= 0");
    }
  }
}

}  // namespace ntvarm::plant
