// A launched lockstep run of the seven-joint arm whose two-finger gripper is locked (robot: {file, lock}),
// under computed-torque control, against the same run of the arm alone (robots/test/arm7.urdf: the same
// bodies with the fingers welded where the lock holds them): the tracking errors agree.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "child_process.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ntvarm::testing::ChildProcess;

const std::string kRobots = NTVARM_TEST_ROBOTS_DIR;

json run(const std::string& name, const std::string& robot, int domain_offset) {
  const std::string dir = "test_scratch/robots_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories("test_scratch");
  const std::string scenario = "test_scratch/robots_" + name + "_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(scenario) << "name: " << name << "\nrobot: " << robot << R"(
dt: 0.002
duration: 2
mode: lockstep
seed: 1
transient: 0.5
controller:
  controllers:
    - {name: ct, type: computed_torque, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.5, amplitude: 0.5, offset: 0}
)";
  const std::string domain = std::to_string(ntvarm::transport::test_domain_id(domain_offset));
  ChildProcess launch("bin/ntv",
                      {"launch", scenario, "--run-dir", dir, "--domain", domain, "--no-plot", "--quiet"});
  EXPECT_EQ(launch.wait_for(std::chrono::seconds(120)), 0) << name;
  std::ifstream in(dir + "/summary.json");
  if (!in) return json::object();
  return json::parse(in);
}

TEST(LockedGripperRun, TracksAsTheArmAlone) {
  const json arm = run("arm_alone", kRobots + "/arm7.urdf", 0);
  const json gripper = run(
      "gripper_locked",
      "{file: " + kRobots + "/gripper_arm.urdf, lock: {finger_left_joint: 0.02, finger_right_joint: 0.02}}",
      1);
  ASSERT_TRUE(arm.value("success", false)) << arm.dump(1);
  ASSERT_TRUE(gripper.value("success", false)) << gripper.dump(1);
  const json& ea = arm["tracking"]["max_abs_error"];
  const json& eg = gripper["tracking"]["max_abs_error"];
  ASSERT_EQ(ea.size(), 7u);
  ASSERT_EQ(eg.size(), 7u);
  EXPECT_EQ(gripper["tracking"]["samples"], arm["tracking"]["samples"]);
  for (std::size_t j = 0; j < 7; ++j) {
    const double a = ea[j].get<double>(), g = eg[j].get<double>();
    // Computed torque with the exact model leaves only the sampling error of the 500 Hz hold.
    EXPECT_LT(a, 1e-2) << "joint " << j;
    // The same bodies, reached by welding in the URDF loader or by locking in the reduction: the models
    // agree to round-off (the reduction tests: 1e-12 relative), so the closed loops do to far better than
    // the error itself.
    EXPECT_NEAR(g, a, 1e-6 * a + 1e-12) << "joint " << j;
  }
  bool noted = false;
  for (const auto& n : gripper["robot_notes"])
    noted = noted || n.get<std::string>().find("locked: finger_left_joint") != std::string::npos;
  EXPECT_TRUE(noted) << gripper["robot_notes"].dump();
}

}  // namespace
