// The robots of robots/test/: each carries one feature real URDFs have; each loads (with the notes and
// warnings that name what was tolerated) or is refused with the one message that names the problem.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/io/urdf.hpp"

namespace ntvarm {
namespace {

std::string test_robot(const std::string& file) { return std::string(NTVARM_TEST_ROBOTS_DIR) + "/" + file; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  for (const auto& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  return all;
}

TEST(TestRobots, ZeroMassBaseWithInertiaLoadsWithANote) {
  const UrdfRobot robot = read_urdf(test_robot("zero_mass_base.urdf"));
  EXPECT_EQ(robot.model.dof(), 2u);
  ASSERT_EQ(robot.notes.size(), 1u);
  expect_mentions(robot.notes[0], {"base", "inertial ignored", "fixed base"});
  EXPECT_TRUE(robot.warnings.empty());
}

TEST(TestRobots, GripperArmLoadsAsATree) {
  const LoadedRobot robot = load_robot_spec(test_robot("gripper_arm.urdf"));
  ASSERT_EQ(robot.model.dof(), 9u);
  const std::vector<std::string> names = {"arm_joint1", "arm_joint2",        "arm_joint3",
                                          "arm_joint4", "arm_joint5",        "arm_joint6",
                                          "arm_joint7", "finger_left_joint", "finger_right_joint"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(robot.model.links[i].joint_name, names[i]);
  EXPECT_EQ(robot.model.parent(8), 6);
  // The hand (0.7 kg) is welded into arm_link7 (0.6 kg).
  EXPECT_NEAR(robot.model.links[6].inertia.mass, 1.3, 1e-15);
  expect_mentions(joined(robot.notes), {"arm_base", "inertial ignored"});
}

TEST(TestRobots, InconsistentInertiaLoadsWithTheAmountAndIsRefusedUnderStrict) {
  const UrdfRobot robot = read_urdf(test_robot("inconsistent_inertia.urdf"));
  ASSERT_EQ(robot.warnings.size(), 1u);
  // Principal moments 0.01, 0.012, 0.0231: I3 - I1 - I2 = 0.0011.
  expect_mentions(robot.warnings[0], {"fore", "triangle inequality", "0.0011 kg m^2"});
  RobotReduction strict;
  strict.strict = true;
  expect_mentions(error_of([&] { load_robot_spec(test_robot("inconsistent_inertia.urdf"), strict); }),
                  {"inconsistent_inertia.urdf", "fore", "triangle", "strict"});
  expect_mentions(error_of([&] {
                    load_robot_spec("{file: " + test_robot("inconsistent_inertia.urdf") + ", strict: true}");
                  }),
                  {"fore", "strict"});
}

TEST(TestRobots, EffortZeroMeansNoLimitFromTheFile) {
  const UrdfRobot robot = read_urdf(test_robot("effort_zero.urdf"));
  EXPECT_TRUE(std::isinf(robot.model.links[1].limits.effort));
  EXPECT_DOUBLE_EQ(robot.model.links[0].limits.effort, 50.0);
  ASSERT_EQ(robot.notes.size(), 1u);
  expect_mentions(robot.notes[0], {"elbow", "effort 0", "no limit", "torque_limit"});
}

TEST(TestRobots, FixedJointsBetweenMovingOnesAreWelded) {
  const Model model = load_robot(test_robot("fixed_between.urdf"));
  ASSERT_EQ(model.dof(), 3u);
  EXPECT_TRUE(model.is_chain());
  EXPECT_NEAR(model.links[0].inertia.mass, 2.8, 1e-15);  // l1 + bracket + plate
  EXPECT_NEAR(model.links[1].inertia.mass, 1.5, 1e-15);  // l2 (l2b is a massless frame)
  EXPECT_EQ(model.links[2].joint_name, "j3");
}

TEST(TestRobots, ContinuousAndPrismaticJoints) {
  const Model model = load_robot(test_robot("continuous_prismatic.urdf"));
  ASSERT_EQ(model.dof(), 3u);
  EXPECT_EQ(model.links[0].joint_type, JointType::Revolute);
  EXPECT_TRUE(std::isinf(model.links[0].limits.upper));  // continuous: no position limits
  EXPECT_EQ(model.links[1].joint_type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(model.links[1].limits.upper, 0.2);
}

TEST(TestRobots, MimicJointsAreRefusedUnlessLocked) {
  const std::string path = test_robot("mimic.urdf");
  expect_mentions(error_of([&] { load_robot(path); }),
                  {path, "elbow", "mimics", "shoulder", "not supported", "lock"});
  const LoadedRobot locked = load_robot_spec("{file: " + path + ", lock: {elbow: 0.5}}");
  ASSERT_EQ(locked.model.dof(), 1u);
  EXPECT_EQ(locked.model.links[0].joint_name, "shoulder");
}

TEST(TestRobots, BadStructureIsRefusedBeforeAnythingRuns) {
  // Each within a second: a cycle used to make the walk from the root run until memory ran out.
  const auto started = std::chrono::steady_clock::now();
  const std::string cycle = test_robot("cycle.urdf");
  expect_mentions(error_of([&] { load_robot(cycle); }),
                  {cycle, "'a'", "child of two joints", "j1", "j3", "cycle"});
  const std::string missing = test_robot("missing_parent.urdf");
  expect_mentions(error_of([&] { load_robot(missing); }), {missing, "nowhere", "j2", "not found"});
  const std::string negative = test_robot("negative_mass.urdf");
  expect_mentions(error_of([&] { load_robot(negative); }), {negative, "fore", "mass", "-1"});
  const std::string negative_inertia = test_robot("negative_inertia.urdf");
  expect_mentions(error_of([&] { load_robot(negative_inertia); }),
                  {negative_inertia, "fore", "inertia", "negative"});
  const std::string massless = test_robot("massless_leaf.urdf");
  expect_mentions(error_of([&] { load_robot(massless); }), {massless, "fore", "mass", "elbow", "zero mass"});
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(1));
}

TEST(TestRobots, MoreJointsThanTheBusCarriesAreRefused) {
  const auto path =
      std::filesystem::temp_directory_path() / ("ntvarm_many_joints_" + std::to_string(::getpid()) + ".urdf");
  {
    std::ofstream out(path);
    out << "<robot name=\"long\"><link name=\"l0\"/>";
    for (int i = 1; i <= 200; ++i) {
      out << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1
          << "\"/><child link=\"l" << i
          << "\"/><origin xyz=\"0 0 0.1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
             "effort=\"1\"/></joint>"
          << "<link name=\"l" << i
          << "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" "
          << "iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>";
    }
    out << "</robot>";
  }
  expect_mentions(error_of([&] { load_robot(path.string()); }), {"200 moving joints", "more than the 16"});
  std::filesystem::remove(path);
}

TEST(RobotSpecs, LockAndChainByName) {
  const std::string arm = test_robot("gripper_arm.urdf");
  const LoadedRobot locked =
      load_robot_spec("{file: " + arm + ", lock: {finger_left_joint: 0.02, finger_right_joint: 0.02}}");
  EXPECT_EQ(locked.model.dof(), 7u);
  EXPECT_TRUE(locked.model.is_chain());
  expect_mentions(joined(locked.notes), {"locked: finger_left_joint = 0.02, finger_right_joint = 0.02"});
  // The chain may end at a frame welded to a moving link (the tcp is welded to arm_link7 through the hand).
  RobotReduction chain;
  chain.chain_base = "arm_base";
  chain.chain_tip = "tcp";
  const LoadedRobot to_tcp = load_robot_spec(arm, chain);
  EXPECT_EQ(to_tcp.model.dof(), 7u);
  expect_mentions(joined(to_tcp.notes), {"chain arm_base -> tcp", "2 joint(s) off the chain"});
  // The same through a specification: text round trip.
  RobotReduction both;
  both.lock = {{"finger_left_joint", 0.01}};
  both.chain_base = "arm_link2";
  both.chain_tip = "finger_left";
  const LoadedRobot round_trip = load_robot_spec(robot_spec(arm, both));
  EXPECT_EQ(round_trip.model.dof(), 5u);  // arm_joint3..7
}

TEST(RobotSpecs, BadReductionsNameTheProblem) {
  const std::string arm = test_robot("gripper_arm.urdf");
  expect_mentions(error_of([&] { load_robot_spec("{file: " + arm + ", lock: {wrist: 0}}"); }),
                  {"lock", "no joint 'wrist'", "arm_joint1", "finger_right_joint"});
  expect_mentions(error_of([&] { load_robot_spec("{file: " + arm + ", lock: {finger_left_joint: 0.5}}"); }),
                  {"finger_left_joint", "outside its limits"});
  expect_mentions(error_of([&] {
                    load_robot_spec("{file: " + arm + ", chain: {base: finger_left, tip: finger_right}}");
                  }),
                  {"chain", "finger_right", "not below", "finger_left"});
  expect_mentions(
      error_of([&] { load_robot_spec("{file: " + arm + ", chain: {base: arm_base, tip: hnad}}"); }),
      {"chain: tip", "no link 'hnad'", "tcp"});
  expect_mentions(error_of([&] { load_robot_spec("{file: " + arm + ", locks: {}}"); }),
                  {"unknown key 'locks'"});
  expect_mentions(error_of([&] { load_robot_spec("{file: " + arm + ", lock: [1, 2]}"); }),
                  {"lock", "mapping"});
  expect_mentions(error_of([&] { load_robot_spec("{lock: {a: 1}}"); }), {"file: missing"});
}

}  // namespace
}  // namespace ntvarm
