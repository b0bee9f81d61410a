// A scenario's robot: as a robot specification {file, lock, chain, strict}: resolved against the scenario's
// folder, reduced before anything starts, handed to the nodes as one string that loads the same model.
#include <gtest/gtest.h>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {
namespace {

const std::string kTail = R"(
dt: 0.002
duration: 1
controller:
  controllers:
    - {name: ct, type: computed_torque, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.5, amplitude: 0.5, offset: 0}
)";

// The scenario file sits in robots/ so that test/gripper_arm.urdf is relative to it.
Scenario parse(const std::string& robot) {
  return parse_scenario(YAML::Load("name: t\nrobot: " + robot + kTail), "s.yaml", NTVARM_ROBOTS_DIR);
}

std::string refusal(const std::string& robot) {
  try {
    (void)parse(robot);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << robot;
  return "";
}

TEST(RobotScenario, LockedGripperIsASevenJointChain) {
  const Scenario s =
      parse("{file: test/gripper_arm.urdf, lock: {finger_left_joint: 0.02, finger_right_joint: 0.02}}");
  EXPECT_EQ(s.model.dof(), 7u);
  EXPECT_TRUE(s.model.is_chain());
  // The nodes get s.robot: it names the file by its absolute path and loads the same model.
  EXPECT_NE(s.robot.find(std::string(NTVARM_ROBOTS_DIR) + "/test/gripper_arm.urdf"), std::string::npos)
      << s.robot;
  const Model again = load_robot(s.robot);
  ASSERT_EQ(again.dof(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(again.links[i].inertia.mass, s.model.links[i].inertia.mass);
    EXPECT_EQ(again.links[i].placement.translation, s.model.links[i].placement.translation);
  }
  bool noted = false, base = false;
  for (const auto& n : s.robot_notes) {
    noted = noted || n.find("locked: finger_left_joint = 0.02") != std::string::npos;
    base = base || n.find("arm_base") != std::string::npos;
  }
  EXPECT_TRUE(noted && base);
}

TEST(RobotScenario, ChainAndWarningsReachTheNotes) {
  const Scenario s = parse("{file: test/gripper_arm.urdf, chain: {base: arm_base, tip: tcp}}");
  EXPECT_EQ(s.model.dof(), 7u);
  const Scenario w = parse("test/inconsistent_inertia.urdf");
  bool warned = false;
  for (const auto& n : w.robot_notes) warned = warned || n.find("warning: link 'fore'") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(RobotScenario, BadSpecificationsAreRefusedBeforeStartWithTheLine) {
  for (const auto& [robot, expected] : std::vector<std::pair<std::string, std::string>>{
           {"{file: test/gripper_arm.urdf, lock: {wrist: 0}}", "no joint 'wrist'"},
           {"{file: test/gripper_arm.urdf, locks: {}}", "locks"},
           {"{file: test/nothing.urdf}", "no file"},
           {"{lock: {a: 0}}", "file"},
           {"test/cycle.urdf", "cycle"},
           {"test/mimic.urdf", "mimics"},
           {"{file: test/inconsistent_inertia.urdf, strict: true}", "strict"}}) {
    const std::string message = refusal(robot);
    EXPECT_NE(message.find("s.yaml:2"), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ntvarm::launch
