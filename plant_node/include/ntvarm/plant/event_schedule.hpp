// The plant events of a run as they fall due: the scheduled ones (PlantOptions::events) and those that
// arrive at run time as PlantEvent messages. Payload changes act at the step boundary at or after their time;
// disturbances add to the commanded torque; a noise change reconfigures the measurement noise at once. A
// run-time event that fails validation is logged and dropped.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/plant/measurement_noise.hpp"
#include "ntvarm/plant/plant_events.hpp"
#include "ntvarm/sim/bullet_arm.hpp"

namespace ntvarm::plant {

class EventSchedule {
 public:
  /// Throws std::invalid_argument for events that do not fit the arm (PlantEvents::validate).
  EventSchedule(const PlantEvents& events, std::size_t dof, std::string node_name);

  /// A PlantEvent from the bus (already filtered by robot id).
  void receive(const msg::PlantEvent& e, MeasurementNoise& noise);
  /// Applies the payload changes due at simulated time t (within half a step of dt).
  void apply_due(double t, double dt, sim::BulletArm& arm);
  /// tau plus the scheduled and run-time disturbances at time t, into applied (sized like tau); `scratch` is
  /// a buffer of the same size.
  void applied_torque(double t, const Eigen::VectorXd& tau, Eigen::VectorXd& scratch,
                      Eigen::VectorXd& applied) const;

 private:
  const PlantEvents& events_;
  std::size_t dof_;
  std::string node_name_;
  std::vector<PayloadChange> pending_payloads_;  // by time
  std::vector<Disturbance> runtime_disturbances_;
};

}  // namespace ntvarm::plant
