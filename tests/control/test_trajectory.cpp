#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ntvarm/trajectory/trajectory.hpp"

namespace ntvarm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Central differences with step h have truncation error h^2/6 |f'''| and round-off ~ eps |f| / h. With
// h = 1e-5, the largest fourth derivative below ((4 pi)^4 / 4 ~ 6e3 for sine f = 2, 2e5 inside the 0.2 s
// smoothed step) gives <= 3e-6 and the round-off <= 3e-10, so 1e-5 of max(1, |derivative|) holds. The test
// times avoid the ends of the minimum-jerk pieces, where the third derivative jumps.
void expect_consistent_derivatives(const JointProfile& p, double t) {
  const double h = 1e-5;
  const JointSample s = sample(p, t), before = sample(p, t - h), after = sample(p, t + h);
  EXPECT_NEAR(s.qd, (after.q - before.q) / (2 * h), 1e-5 * std::max(1.0, std::abs(s.qd)))
      << profile_type(p) << " t=" << t;
  EXPECT_NEAR(s.qdd, (after.qd - before.qd) / (2 * h), 1e-5 * std::max(1.0, std::abs(s.qdd)))
      << profile_type(p) << " t=" << t;
}

TEST(JointProfiles, DerivativesMatchFiniteDifferences) {
  const std::vector<JointProfile> profiles = {CosineProfile(1.0),
                                              CosineProfile(2.0, 0.5, -0.3),
                                              SineProfile(0.5),
                                              SineProfile(2.0, 0.25, 0.1),
                                              MinimumJerkProfile(0.2, 1.0, 0.5, 1.5),
                                              StepProfile(0.0, 0.785, 1.0, 0.4),
                                              HoldProfile(0.3)};
  for (const auto& p : profiles) {
    for (double t : {0.13, 0.61, 0.97, 1.05, 1.37, 1.9, 2.71}) expect_consistent_derivatives(p, t);
  }
}

TEST(JointProfiles, ThesisTrajectoriesHaveTheirClosedForms) {
  // q_d = 1 - cos(pi t) (Section 5.3): rest at 0, peak 2 at t = 1, q_d'' = pi^2 cos(pi t).
  const CosineProfile c;
  EXPECT_DOUBLE_EQ(c.at(0).q, 0.0);
  EXPECT_DOUBLE_EQ(c.at(0).qd, 0.0);
  EXPECT_NEAR(c.at(1.0).q, 2.0, 1e-15);
  EXPECT_NEAR(c.at(0.5).qd, std::numbers::pi, 1e-14);
  EXPECT_NEAR(c.at(0.0).qdd, std::numbers::pi * std::numbers::pi, 1e-14);
  // q_d = 1 + sin(2 pi f t) (Section 6.5).
  const SineProfile s(2.0);
  EXPECT_DOUBLE_EQ(s.at(0).q, 1.0);
  EXPECT_NEAR(s.at(0.125).q, 2.0, 1e-15);
  EXPECT_NEAR(s.at(0).qd, 4 * std::numbers::pi, 1e-14);
  // Offset and amplitude.
  const CosineProfile shifted(0.5, 0.25, 1.0);
  EXPECT_NEAR(shifted.at(2.0).q, 1.5, 1e-15);
}

TEST(JointProfiles, MinimumJerkAndStep) {
  const MinimumJerkProfile m(1.0, 3.0, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(m.at(0.0).q, 1.0);
  EXPECT_DOUBLE_EQ(m.at(0.5).qd, 0.0);
  EXPECT_NEAR(m.at(1.5).q, 2.0, 1e-15);
  EXPECT_NEAR(m.at(1.5).qd, 1.875 * 2.0 / 2.0, 1e-14);  // peak speed 15/8 of the mean speed
  EXPECT_NEAR(m.at(1.5).qdd, 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(m.at(2.5).q, 3.0);
  EXPECT_DOUBLE_EQ(m.at(9.0).qdd, 0.0);

  const StepProfile ideal(0.0, 0.785, 1.0);
  EXPECT_DOUBLE_EQ(ideal.at(0.999).q, 0.0);
  EXPECT_DOUBLE_EQ(ideal.at(1.0).q, 0.785);
  EXPECT_DOUBLE_EQ(ideal.at(1.0).qd, 0.0);
  const StepProfile smooth(0.0, 0.785, 1.0, 0.2);
  EXPECT_DOUBLE_EQ(smooth.at(0.9).q, 0.0);
  EXPECT_NEAR(smooth.at(1.0).q, 0.3925, 1e-15);
  EXPECT_DOUBLE_EQ(smooth.at(1.1).q, 0.785);
}

TEST(JointProfiles, BadParametersThrow) {
  EXPECT_THROW(CosineProfile(0.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile(-1.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile(1.0, kNaN), std::invalid_argument);
  EXPECT_THROW(SineProfile(1.0, 1.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(MinimumJerkProfile(0, 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(MinimumJerkProfile(0, kNaN, 0, 1), std::invalid_argument);
  EXPECT_THROW(StepProfile(0, 1, 0, -0.1), std::invalid_argument);
  EXPECT_THROW(HoldProfile{kNaN}, std::invalid_argument);
  EXPECT_THROW(CosineProfile().at(kNaN), std::invalid_argument);
}

TEST(JointwiseTrajectory, EachJointFollowsItsOwnProfile) {
  const JointwiseTrajectory traj({CosineProfile(0.5), StepProfile(0.0, 0.785, 0.0), HoldProfile(-0.2)});
  ASSERT_EQ(traj.dof(), 3u);
  const TrajectoryPoint p = traj.at(1.0);
  EXPECT_NEAR(p.q(0), 1.0 - std::cos(0.5 * std::numbers::pi), 1e-15);
  EXPECT_DOUBLE_EQ(p.q(1), 0.785);
  EXPECT_DOUBLE_EQ(p.q(2), -0.2);
  EXPECT_DOUBLE_EQ(p.qd(2), 0.0);
  const JointwiseTrajectory uniform(CosineProfile(), 2);
  EXPECT_EQ(uniform.at(0.3).q(0), uniform.at(0.3).q(1));
  EXPECT_THROW(JointwiseTrajectory(std::vector<JointProfile>{}), std::invalid_argument);
  EXPECT_THROW(traj.at(kNaN), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm
