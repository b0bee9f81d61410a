#include "ntvarm/trajectory/trajectory.hpp"

#include <stdexcept>

namespace ntvarm {

JointwiseTrajectory::JointwiseTrajectory(std::vector<JointProfile> profiles)
    : profiles_(std::move(profiles)) {
  if (profiles_.empty())
    throw std::invalid_argument("jointwise trajectory: needs at least one joint profile");
}

JointwiseTrajectory::JointwiseTrajectory(const JointProfile& profile, std::size_t dof)
    : JointwiseTrajectory(std::vector<JointProfile>(dof, profile)) {}

TrajectoryPoint JointwiseTrajectory::at(double t) const {
  const auto n = static_cast<Eigen::Index>(profiles_.size());
  TrajectoryPoint p{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointSample s = sample(profiles_[static_cast<std::size_t>(i)], t);
    p.q(i) = s.q;
    p.qd(i) = s.qd;
    p.qdd(i) = s.qdd;
  }
  return p;
}

}  // namespace ntvarm
