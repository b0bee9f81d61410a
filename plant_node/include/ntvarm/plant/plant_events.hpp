// Scheduled changes of the simulated plant: payload changes, external disturbance torques, measurement noise.
// From the plant's configuration (plant_config.hpp) or at run time from PlantEvent messages.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/plant/measurement_noise.hpp"

namespace ntvarm::plant {

struct PayloadChange {
  double time = 0.0;  // s of simulated time
  int link = 0;       // 0-based
  double mass = 0.0;  // new link mass, kg (centre of mass and inertia about it kept)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(time).doc("when, in simulated time").unit("s").required());
    a->Visit(NTVARM_FIELD(link).doc("0-based link").min(0).required());
    a->Visit(NTVARM_FIELD(mass)
                 .doc("new link mass (centre of mass and inertia about it kept)")
                 .unit("kg")
                 .positive()
                 .required());
  }
};

/// tau_d(t) = amplitude * (frequency > 0 ? sin(2 pi frequency (t - start)) : 1) for start <= t < stop.
struct Disturbance {
  double start = 0.0;
  double stop = 1e300;
  double frequency = 0.0;  // Hz
  Eigen::VectorXd amplitude;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(start).doc("first time it acts").unit("s"));
    a->Visit(NTVARM_FIELD(stop).doc("first time it no longer acts").unit("s"));
    a->Visit(NTVARM_FIELD(frequency).doc("sine frequency; 0: a constant torque").unit("Hz").non_negative());
    a->Visit(NTVARM_FIELD(amplitude)
                 .doc("torque per joint")
                 .unit("N m")
                 .shape(config::Shape::per_joint)
                 .required());
  }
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

}  // namespace ntvarm::plant
