// Eight two-link arms as keyed instances of one domain (robot_id 0..7), each with its own plant_node and
// controller_node, in lockstep. All of them share the joint state and joint command topics, so every
// controller receives every arm's state and every plant every controller's command: each arm must still
// apply exactly its own controller's commands and reach its own set point.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../support/child_process.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm {
namespace {

using nlohmann::json;
using testing::ChildProcess;

constexpr int kRobots = 8;  // 16 participants in one domain, within the loopback configuration's 24
constexpr double kDt = 0.002, kDuration = 3.0;
constexpr std::uint64_t kSteps = 1500;  // kDuration / kDt
constexpr double kKp = 400.0, kKd = 80.0;

// Robot r's set point: 0.1 rad from its neighbours' on each joint, so an arm driven by another arm's
// controller (or by the sum of several) ends far outside the tolerance.
double target(int robot, int joint) { return joint == 0 ? 0.3 + 0.1 * robot : -0.4 + 0.1 * robot; }

// PD plus exact gravity compensation (the model is the plant's): M(q) e'' + C e' + kd e' + kp e = 0 with
// scalar gains, so near the set point each mode of M, inertia mu, decays at kd / 2 mu when underdamped and
// at least at kp / kd when overdamped. For the Appendix A arm (point masses m1 = 10, m2 = 5 kg at l1 = 0.7,
// l2 = 0.5 m) mu <= trace M <= m1 l1^2 + m2 (l1 + l2)^2 + m2 l2^2 = 13.35 kg m^2, so the slowest rate is
// min(80 / 26.7, 400 / 80) = 3.0 1/s, with damping ratio >= kd / (2 sqrt(kp mu)) = 0.55 (overshoot factor
// 1 / sqrt(1 - 0.55^2) = 1.2). From rest at q = 0 the largest initial error is 1.0 rad (robot 7, joint 1):
// after 3 s the linear bound is 1.0 * 1.2 * e^-9 = 1.5e-4 rad. Ten times that leaves room for the
// large-motion start, which the linearization does not cover; it is still 60 times below the spacing of the
// targets.
double tolerance() {
  const double mu_max = 10.0 * 0.49 + 5.0 * 1.44 + 5.0 * 0.25;
  const double rate = std::min(kKd / (2.0 * mu_max), kKp / kKd);
  const double zeta = kKd / (2.0 * std::sqrt(kKp * mu_max));
  const double e0 = std::abs(target(kRobots - 1, 0));
  return 10.0 * e0 / std::sqrt(1.0 - zeta * zeta) * std::exp(-rate * kDuration);
}

json last_json_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') last = line;
  }
  return last.empty() ? json(nullptr) : json::parse(last);
}

TEST(MultiRobot, EightArmsInOneDomainEachHoldItsOwnSetPoint) {
  const std::string dir = testing::scratch_dir("multi_robot");
  const std::string domain = std::to_string(transport::test_domain_id(53));
  std::vector<std::unique_ptr<ChildProcess>> controllers, plants;
  for (int r = 0; r < kRobots; ++r) {
    const std::string id = std::to_string(r), config = dir + "/controller_" + id + ".yaml";
    std::ofstream(config) << "controllers: [{name: pd, type: pd_gravity, params: {kp: " << kKp
                          << ", kv: " << kKd << "}}]\n"
                          << "trajectory: {joints: [{type: hold, value: " << target(r, 0)
                          << "}, {type: hold, value: " << target(r, 1) << "}]}\n";
    controllers.push_back(std::make_unique<ChildProcess>(
        "bin/controller_node",
        std::vector<std::string>{"--domain", domain, "--robot-id", id, "--name", "controller_" + id,
                                 "--config", config, "--mode", "lockstep", "--log-level", "warn"},
        dir + "/controller_" + id + ".out"));
  }
  for (int r = 0; r < kRobots; ++r) {
    const std::string id = std::to_string(r);
    // No --source filter: the robot id is all that keeps the other arms' commands out. Every plant waits for
    // all the command writers, so the arms run at the same time.
    plants.push_back(std::make_unique<ChildProcess>("bin/plant_node",
                                                    std::vector<std::string>{"--domain",
                                                                             domain,
                                                                             "--robot-id",
                                                                             id,
                                                                             "--name",
                                                                             "plant_" + id,
                                                                             "--mode",
                                                                             "lockstep",
                                                                             "--dt",
                                                                             "0.002",
                                                                             "--duration",
                                                                             "3",
                                                                             "--expect-controllers",
                                                                             std::to_string(kRobots),
                                                                             "--lockstep-timeout",
                                                                             "2",
                                                                             "--summary",
                                                                             dir + "/plant_" + id + ".json",
                                                                             "--log-level",
                                                                             "warn"},
                                                    dir + "/plant_" + id + ".out"));
  }
  for (int r = 0; r < kRobots; ++r) {
    EXPECT_EQ(plants[r]->wait_for(std::chrono::seconds(200)), 0) << "plant " << r << " failed; see " << dir;
  }
  // Each controller stops at its own plant's FINISHED.
  for (int r = 0; r < kRobots; ++r) {
    EXPECT_EQ(controllers[r]->wait_for(std::chrono::seconds(20)), 0) << "controller " << r << "; see " << dir;
  }
  const double tol = tolerance();
  ASSERT_LT(tol, 0.01);
  for (int r = 0; r < kRobots; ++r) {
    SCOPED_TRACE("robot " + std::to_string(r));
    const json p = json::parse(testing::read_file(dir + "/plant_" + std::to_string(r) + ".json"));
    const json c = last_json_line(dir + "/controller_" + std::to_string(r) + ".out");
    ASSERT_FALSE(c.is_null());
    // Exactly one command per step applied, each from this arm's controller: another arm's command for
    // the same step would be a second one (or a refused one).
    EXPECT_EQ(p["steps"], kSteps);
    EXPECT_EQ(p["commands_applied"], kSteps);
    EXPECT_EQ(p["missed_periods"], 0);
    for (const auto& [reason, count] : p["rejected"].items()) EXPECT_EQ(count, 0) << reason;
    EXPECT_NEAR(p["final_q"][0].get<double>(), target(r, 0), tol);
    EXPECT_NEAR(p["final_q"][1].get<double>(), target(r, 1), tol);
    // The controller saw the other arms' states (the topic is shared) and answered only its own arm's.
    EXPECT_GT(c["other_robot_states"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(c["foreign_states"], 0);
    EXPECT_EQ(c["bad_states"], 0);
    EXPECT_GE(c["commands"].get<std::uint64_t>(), kSteps);
    EXPECT_LE(c["commands"].get<std::uint64_t>(), kSteps + 1);  // + the state after the last step
  }
}

}  // namespace
}  // namespace ntvarm
