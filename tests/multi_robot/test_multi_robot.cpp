// Eight two-link arms as keyed instances of one domain (robot_id 0..7), each with its own plant_node and
// controller_node, in lockstep. All of them share the joint state and joint command topics, so every
// controller receives every arm's state and every plant every controller's command: each arm must still
// apply exactly its own controller's commands: it ends where its own controller alone drives it.
#include <gtest/gtest.h>

#include <array>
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

// The arm each robot should end at, from the Appendix A closed forms (point masses m1 = 10, m2 = 5 kg at
// l1 = 0.7, l2 = 0.5 m), not the project's dynamics: PD plus exact gravity compensation leaves
// M(q) q'' + C(q, q') q' = -kp (q - q_r) - kd q', the command computed from the state at the start of each
// step and held over it (lockstep), integrated as Bullet's step integrates it (semi-implicit Euler: q' first,
// then q with the new q'), from rest at q = 0.
std::array<double, 2> expected_final_q(int robot) {
  constexpr double m1 = 10.0, m2 = 5.0, l1 = 0.7, l2 = 0.5;
  double q1 = 0.0, q2 = 0.0, w1 = 0.0, w2 = 0.0;
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    const double c = std::cos(q2), h = m2 * l1 * l2 * std::sin(q2);
    const double m11 = m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c),
                 m12 = m2 * (l2 * l2 + l1 * l2 * c), m22 = m2 * l2 * l2;
    const double r1 = -kKp * (q1 - target(robot, 0)) - kKd * w1 + h * (2 * w1 * w2 + w2 * w2),
                 r2 = -kKp * (q2 - target(robot, 1)) - kKd * w2 - h * w1 * w1;
    const double det = m11 * m22 - m12 * m12;
    w1 += kDt * (m22 * r1 - m12 * r2) / det;
    w2 += kDt * (m11 * r2 - m12 * r1) / det;
    q1 += kDt * w1;
    q2 += kDt * w2;
  }
  return {q1, q2};
}

// Bullet's step is that integration up to round-off (~10 eps |q''| per step, adding up like T^2: ~1e-11 rad
// here with |q''| <= 400 rad/s^2 at the start), the controller's gravity model cancels the plant's to
// rounding and lockstep makes the run exact: 1e-9 rad, the bound tests/plant sets on Bullet against this
// integration. The targets are 0.1 rad apart, so a command from another arm, or a step without its own, is
// far outside (at 3 s each arm is still 1e-5..6.5e-5 rad short of its set point, on its way there).
constexpr double kTolerance = 1e-9;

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
  // No --source filter: the robot id is all that keeps the other arms' commands out. Every plant waits for
  // every controller by name (its READY, its state reader, its command writer), so the arms run at the same
  // time and no arm starts before its own controller is there.
  std::string all_controllers;
  for (int r = 0; r < kRobots; ++r)
    all_controllers += (r ? ",controller_" : "controller_") + std::to_string(r);
  for (int r = 0; r < kRobots; ++r) {
    const std::string id = std::to_string(r);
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
                                                                             "--peers",
                                                                             all_controllers,
                                                                             "--state-readers",
                                                                             all_controllers,
                                                                             "--command-writers",
                                                                             all_controllers,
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
    const std::array<double, 2> expected = expected_final_q(r);
    EXPECT_NEAR(p["final_q"][0].get<double>(), expected[0], kTolerance);
    EXPECT_NEAR(p["final_q"][1].get<double>(), expected[1], kTolerance);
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
