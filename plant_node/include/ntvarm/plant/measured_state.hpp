// The joint state the plant publishes each step: the truth read from the arm, the measurement (truth plus
// seeded noise) and the message carrying both, in buffers sized once (the per-step path allocates nothing).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "ntvarm/plant/measurement_noise.hpp"
#include "ntvarm/sim/bullet_arm.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::plant {

class MeasuredState {
 public:
  MeasuredState(std::uint32_t robot_id, Eigen::Index dof, NoiseConfig noise);

  /// The message of `step` at simulated time `sim_time` from the arm's truth, stamped with the wall clock
  /// now.
  void prepare(const sim::JointState& truth, std::uint64_t step, double sim_time, bool hold_active);

  const transport::Sample<msg::JointState>& sample() const { return msg_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  /// When the last prepared state was stamped (CLOCK_REALTIME ns; 0: none yet).
  std::int64_t wall_time_ns() const { return wall_ns_; }
  MeasurementNoise& noise() { return noise_; }

 private:
  std::uint32_t robot_id_;
  MeasurementNoise noise_;
  transport::Sample<msg::JointState> msg_;
  Eigen::VectorXd q_, qd_;  // measured
  std::int64_t wall_ns_ = 0;
};

}  // namespace ntvarm::plant
