// Desired joint trajectories: {q, qd, qdd} as analytic functions of time.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "ntvarm/trajectory/joint_profiles.hpp"

namespace ntvarm {

struct TrajectoryPoint {
  Eigen::VectorXd q;
  Eigen::VectorXd qd;
  Eigen::VectorXd qdd;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual std::size_t dof() const = 0;
  /// Desired state at time t (t must be finite; throws std::invalid_argument otherwise).
  virtual TrajectoryPoint at(double t) const = 0;
};

/// One JointProfile per joint.
class JointwiseTrajectory final : public Trajectory {
 public:
  /// Throws std::invalid_argument when `profiles` is empty.
  explicit JointwiseTrajectory(std::vector<JointProfile> profiles);
  /// The same profile on each of `dof` joints (dof > 0).
  JointwiseTrajectory(const JointProfile& profile, std::size_t dof);

  std::size_t dof() const override { return profiles_.size(); }
  TrajectoryPoint at(double t) const override;
  const std::vector<JointProfile>& profiles() const { return profiles_; }

 private:
  std::vector<JointProfile> profiles_;
};

}  // namespace ntvarm
