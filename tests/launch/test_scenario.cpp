// Scenarios are checked in full before anything starts: every refusal names the file, the line and the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {
namespace {

const char* kValid = R"(name: t
robot: thesis2link
dt: 0.002
duration: 2
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 100, kv: 20}}
  trajectory: {type: sine, frequency: 0.5}
)";

Scenario parse(const std::string& text) { return parse_scenario(YAML::Load(text), "s.yaml", "."); }

// The message of the refusal of `text` (the test fails when it is accepted).
std::string refusal(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

TEST(Scenario, ValidScenarioParses) {
  const Scenario s = parse(kValid);
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.model.dof(), 2u);
  EXPECT_EQ(s.steps(), 1000u);
  EXPECT_TRUE(s.lockstep);
  EXPECT_FALSE(s.estimator);
  EXPECT_EQ(s.controller.host.controllers.at(0).type, "pd_gravity");
}

TEST(Scenario, SchedulingOfARealtimeRun) {
  const std::string realtime = std::string(kValid) + "mode: realtime\n";
  EXPECT_FALSE(parse(realtime).scheduling.has_value());
  const Scenario defaults = parse(realtime + "scheduling: {}\n");
  ASSERT_TRUE(defaults.scheduling.has_value());
  EXPECT_EQ(defaults.scheduling->priority, 70);
  EXPECT_EQ(defaults.scheduling->placement, "one_cpu");
  const Scenario given = parse(realtime + "scheduling: {priority: 0, placement: split}\n");
  EXPECT_EQ(given.scheduling->priority, 0);
  EXPECT_EQ(given.scheduling->placement, "split");
}

TEST(Scenario, ShippedScenariosParse) {
  for (const auto& entry : std::filesystem::recursive_directory_iterator(NTVARM_SCENARIOS_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW((void)load_scenario(entry.path().string())) << entry.path();
  }
}

TEST(Scenario, UnknownKeyNamesLineAndKey) {
  const std::string m = refusal(std::string(kValid) + "durration: 3\n");
  EXPECT_NE(m.find("s.yaml:9: durration: unknown key"), std::string::npos) << m;
}

TEST(Scenario, WrongTypeNamesLineAndKey) {
  std::string text = kValid;
  text.replace(text.find("dt: 0.002"), 9, "dt: fast");
  const std::string m = refusal(text);
  EXPECT_NE(m.find("s.yaml:3: dt: 'fast' is not a number"), std::string::npos) << m;
}

TEST(Scenario, ControllerSectionErrorsCarryTheScenarioLine) {
  std::string text = kValid;
  text.replace(text.find("params:"), 7, "parms:");
  const std::string m = refusal(text);
  EXPECT_NE(m.find("s.yaml:7: controller.controllers[0].parms: unknown key"), std::string::npos) << m;
}

TEST(Scenario, MissingRobotFileIsRefused) {
  std::string text = kValid;
  text.replace(text.find("thesis2link"), 11, "no_such_arm.urdf");
  const std::string m = refusal(text);
  EXPECT_NE(m.find("s.yaml:2: robot: no built-in robot of that name and no file"), std::string::npos) << m;
  EXPECT_NE(m.find("no_such_arm.urdf"), std::string::npos) << m;
}

TEST(Scenario, MalformedRobotFileIsRefused) {
  const std::string path = "test_scratch_bad_robot.urdf";
  std::ofstream(path) << "<robot name='x'><link name='a'>";
  std::string text = kValid;
  text.replace(text.find("thesis2link"), 11, std::filesystem::absolute(path).string());
  const std::string m = refusal(text);
  EXPECT_NE(m.find("s.yaml:2: robot:"), std::string::npos) << m;
  std::filesystem::remove(path);
}

TEST(Scenario, ValuesAreCheckedAgainstTheRobot) {
  EXPECT_NE(refusal(std::string(kValid) + "plant: {q0: [0, 0, 0]}\n")
                .find("plant.q0: expected n values (n = 2), got 3"),
            std::string::npos);
  EXPECT_NE(refusal(std::string(kValid) + "plant: {payload_changes: [{time: 1, link: 2, mass: 1}]}\n")
                .find("plant.payload_changes[0].link: the robot has links 0..1"),
            std::string::npos);
  EXPECT_NE(refusal(std::string(kValid) + "plant: {payload_changes: [{time: 1, link: 1, mass: -1}]}\n")
                .find("plant.payload_changes[0].mass: must be > 0"),
            std::string::npos);
  EXPECT_NE(
      refusal(std::string(kValid) + "estimator: {unknown_links: [5]}\n").find("estimator.unknown_links[0]"),
      std::string::npos);
  EXPECT_NE(
      refusal(std::string(kValid) + "mode: fast\n").find("s.yaml:9: mode: expected lockstep or realtime"),
      std::string::npos);
  EXPECT_NE(refusal(std::string(kValid) + "scheduling: {priority: 70}\n")
                .find("scheduling: only for mode: realtime"),
            std::string::npos);
  const std::string realtime = std::string(kValid) + "mode: realtime\n";
  EXPECT_NE(refusal(realtime + "scheduling: {priority: 1}\n").find("scheduling.priority: must be 0"),
            std::string::npos);
  EXPECT_NE(refusal(realtime + "scheduling: {priority: 97}\n").find("scheduling.priority"),
            std::string::npos);
  EXPECT_NE(refusal(realtime + "scheduling: {placement: everywhere}\n")
                .find("scheduling.placement: expected one of one_cpu, shared, split, fifo_any, none"),
            std::string::npos);
  EXPECT_NE(refusal(realtime + "scheduling: {cpu: 1}\n").find("scheduling.cpu: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal(std::string(kValid) + "transient: 5\n").find("transient: must be in [0, duration)"),
            std::string::npos);
  EXPECT_NE(
      refusal(std::string(kValid) + "estimator: {lambda: 1.5}\n").find("estimator.lambda: must be (0, 1]"),
      std::string::npos);
  EXPECT_NE(refusal(std::string(kValid) + "recorder: {compression: gzip}\n").find("recorder.compression"),
            std::string::npos);
}

TEST(Scenario, UnknownControllerTypeIsRefusedBeforeStart) {
  std::string text = kValid;
  text.replace(text.find("pd_gravity"), 10, "pid_magic");
  // The controller's own checks run at parse time (the node would refuse it too, but only after starting).
  EXPECT_THROW((void)parse(text), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::launch
