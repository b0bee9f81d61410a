// Scheduled changes of the simulated plant: payload changes, external disturbance torques, measurement noise.
// From the command line, from a YAML file, or at run time from PlantEvent messages.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ntvarm/plant/measurement_noise.hpp"

namespace ntvarm::plant {

struct PayloadChange {
  double time = 0.0;  // s of simulated time
  int link = 0;       // 0-based
  double mass = 0.0;  // new link mass, kg (centre of mass and inertia about it kept)
};

/// tau_d(t) = amplitude * (frequency > 0 ? sin(2 pi frequency (t - start)) : 1) for start <= t < stop.
struct Disturbance {
  double start = 0.0;
  double stop = 1e300;
  double frequency = 0.0;  // Hz
  Eigen::VectorXd amplitude;
};

struct PlantEvents {
  std::vector<PayloadChange> payload_changes;
  std::vector<Disturbance> disturbances;
  NoiseConfig noise;

  /// Sum of the active disturbances at time t (size n).
  Eigen::VectorXd disturbance(double t, Eigen::Index n) const;
  /// The same sum written into tau (of size n), without allocating: the plant's per-step path.
  void disturbance_into(double t, Eigen::Ref<Eigen::VectorXd> tau) const;
  /// Throws std::invalid_argument for a link out of range, a non-positive mass, a wrong amplitude size.
  void validate(std::size_t dof) const;
};

/// YAML:
///   payload_changes: [{time: 3.0, link: 1, mass: 10.0}]
///   disturbances: [{start: 1.0, stop: 2.0, frequency: 0.0, amplitude: [1.0, 0.0]}]
///   noise: {distribution: uniform, position: 0.1, velocity: 0.1, seed: 7}
/// Unknown keys and wrong types are errors naming the file, line and key.
PlantEvents load_plant_events(const std::string& path);

/// "TIME:LINK:MASS" (the command-line form).
PayloadChange parse_payload_change(const std::string& text);

}  // namespace ntvarm::plant
