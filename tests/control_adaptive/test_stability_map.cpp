// The in-process loop of the stability maps (experiments/robot_loop.hpp) and the maps' bookkeeping.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/control/controller_factory.hpp"
#include "ntvarm/control/robot_mrac.hpp"
#include "ntvarm/experiments/robot_loop.hpp"
#include "ntvarm/experiments/stability_map.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm::experiments {
namespace {

// A constant torque, whatever the state: the plant's motion then does not depend on what the controller sees.
class ConstantTorque final : public Controller {
 public:
  std::string type() const override { return "constant"; }
  void reset(const ControlInput&, bool) override {}
  Eigen::VectorXd update(const ControlInput&) override { return Eigen::Vector2d(80.0, 20.0); }
  Eigen::VectorXd adaptive_state() const override { return {}; }
  void restore_adaptive_state(const Eigen::VectorXd&) override {}
};

std::vector<Eigen::VectorXd> seen_positions(int delay) {
  RobotLoopScenario s;
  s.duration = 0.2;
  s.control_rate = 1000.0;
  s.state_delay_steps = delay;
  s.divergence_error = 1e9;
  ConstantTorque c;
  std::vector<Eigen::VectorXd> seen;
  simulate_robot_loop(s, c,
                      [&](long, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&) {
                        seen.push_back(q);
                      });
  return seen;
}

TEST(RobotLoop, StateDelayShowsTheStateOfDStepsBefore) {
  // Open loop, the plant moves the same with any delay: what the controller sees at step k with delay d is
  // what it sees at step k - d without (the initial state before that). Same arithmetic: exact equality.
  const auto undelayed = seen_positions(0);
  const auto delayed = seen_positions(3);
  ASSERT_EQ(undelayed.size(), delayed.size());
  ASSERT_GT(undelayed.back().norm(), 0.1);  // the arm moved
  for (std::size_t k = 0; k < delayed.size(); ++k) {
    const Eigen::VectorXd expected = k < 3 ? Eigen::VectorXd(Eigen::VectorXd::Zero(2)) : undelayed[k - 3];
    EXPECT_EQ(delayed[k], expected) << "step " << k;
  }
}

TEST(RobotMrac, PreviousSampleEulerUsesTheSampleBefore) {
  // (5.30) without leakage (sigma = 0): from Theta = 0, after updates at samples a and b the one integrating
  // step used sample a's drive (previous-sample Euler) or sample b's (current-sample Euler), so each equals
  // the other variant's state after the update at its own sample.
  RobotMracParams p;
  p.sigma_scale = 0.0;
  ControlInput a;
  a.q = Eigen::Vector2d(0.1, -0.2);
  a.qd = Eigen::Vector2d(0.3, 0.0);
  a.q_desired = a.qd_desired = a.qdd_desired = Eigen::Vector2d::Zero();
  a.dt = 0.001;
  ControlInput b = a;
  b.q = Eigen::Vector2d(-0.4, 0.5);
  b.time = 0.001;
  p.integration = AdaptiveLawIntegration::previous_sample_euler;
  RobotMrac previous(2, p);
  previous.update(a);  // no previous sample yet: no step
  EXPECT_EQ(previous.theta().norm(), 0.0);
  previous.update(b);
  p.integration = AdaptiveLawIntegration::current_sample_euler;
  RobotMrac current(2, p);
  current.update(a);
  EXPECT_LT((previous.theta() - current.theta()).norm(), 1e-15 * (1.0 + current.theta().norm()));
  const Model arm = builtin_robot("thesis2link");
  for (const char* type : {"robot_mrac", "slotine_li"}) {
    for (const AdaptiveLawIntegration i : adaptive_law_integrations())
      EXPECT_NO_THROW(make_controller(type, arm, {{"integration", to_string(i)}})) << to_string(i);
    EXPECT_THROW(make_controller(type, arm, {{"integration", "euler"}}), std::invalid_argument) << type;
    EXPECT_THROW(make_controller(type, arm, {{"integration", {1.0}}}), std::invalid_argument) << type;
  }
}

TEST(StabilityMap, LogGridAndMinimumRate) {
  const std::vector<double> grid = log_rate_grid();
  ASSERT_EQ(grid.size(), 14u);  // 250 * 2^(i/2), i = 0..12 (250 ... 16000), and 20000
  EXPECT_EQ(grid.front(), 250.0);
  EXPECT_EQ(grid[1], 354.0);  // round(250 sqrt 2)
  EXPECT_EQ(grid[2], 500.0);
  EXPECT_EQ(grid[12], 16000.0);
  EXPECT_EQ(grid.back(), 20000.0);

  const std::vector<double> rates = {250, 500, 1000, 2000};
  std::vector<ClaimCheck> checks(4);
  checks[0].holds = true;  // a lucky low rate below a failure
  checks[1].holds = false;
  checks[2].holds = checks[3].holds = true;
  bool below = false;
  EXPECT_EQ(minimum_rate(rates, checks, &below), 1000.0);
  EXPECT_TRUE(below);
  checks[3].holds = false;
  EXPECT_TRUE(std::isnan(minimum_rate(rates, checks, &below)));
  EXPECT_THROW(minimum_rate({250}, checks), std::invalid_argument);
  EXPECT_THROW(check_claim("6.9", MapPoint{}), std::invalid_argument);
}

TEST(StabilityMap, FastTrackingNeedsMoreThanTheStated500Hz) {
  // 6.5.3 at the stated 500 Hz with previous-sample Euler: the fast path diverges (section 6.5's literal
  // setting, a separate simulation, diverges at t = 0.75 s); at 5 kHz both speeds hold.
  MapPoint p;
  p.rate = 500.0;
  p.frequency = 2.0;
  const ClaimCheck low = check_claim("6.5.3", p);
  EXPECT_FALSE(low.holds);
  EXPECT_GT(low.earliest_divergence, 0.5);
  EXPECT_LT(low.earliest_divergence, 1.0);
  p.rate = 5000.0;
  const ClaimCheck high = check_claim("6.5.3", p);
  EXPECT_TRUE(high.holds) << high.figure;
  EXPECT_LT(high.figure, 0.1);
}

}  // namespace
}  // namespace ntvarm::experiments
