// Everything a node would refuse, or run wrongly, once started is refused when the scenario is parsed, with
// "file:line: key: what" (launch/scenario_checks.hpp, node_common/yaml_checks.hpp). Each case is the bad
// scenario of issue 19 that used to start the nodes (or run and say success).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;

// Line 1 name, 2 robot, 3 dt, 4 duration, 5 controller, 6 controllers, 7 the pd, 8 trajectory.
std::string scenario(const std::string& dt = "0.002", const std::string& duration = "2",
                     const std::string& trajectory = "{type: sine, frequency: 0.5}",
                     const std::string& more = "") {
  return "name: t\nrobot: thesis2link\ndt: " + dt + "\nduration: " + duration +
         "\ncontroller:\n  controllers:\n    - {name: pd, type: pd_gravity, params: {kp: 100, kv: 20}}\n"
         "  trajectory: " +
         trajectory + "\n" + more;
}

// The refusal of `text` as `ntv launch` reads a file (parse_yaml, then parse_scenario).
std::string refusal(const std::string& text, const std::string& base_dir = ".") {
  try {
    (void)parse_scenario(parse_yaml(text, "s.yaml"), "s.yaml", base_dir);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path("test_scratch") / ("scenario_checks_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return fs::absolute(dir / name).string();
}

TEST(ScenarioChecks, TheValidScenarioParses) {
  EXPECT_NO_THROW((void)parse_scenario(parse_yaml(scenario(), "s.yaml"), "s.yaml", "."));
}

TEST(ScenarioChecks, DtLongerThanTheDurationOrTheArm) {
  EXPECT_EQ(refusal(scenario("1e308")).rfind("s.yaml:3: dt: 1e+308 s is longer than the duration (2 s)", 0),
            0u)
      << refusal(scenario("1e308"));
  EXPECT_EQ(refusal(scenario("20", "10")).rfind("s.yaml:3: dt: 20 s is longer than the duration (10 s)", 0),
            0u);
  EXPECT_EQ(refusal(scenario("0.5", "10")).rfind("s.yaml:3: dt: 0.5 s is above 0.1 s", 0), 0u);
  EXPECT_EQ(refusal(scenario("1e-5", "1", "{type: sine}", "mode: realtime\n"))
                .rfind("s.yaml:3: dt: 1e-05 s in realtime is below 0.0002 s", 0),
            0u);
}

// The viz: section is read by viz_node's declaration (viz_config.hpp): its ranges and its keys, at the line.
TEST(ScenarioChecks, VizSectionByItsDeclaration) {
  EXPECT_NE(
      refusal(scenario("0.002", "2", "{type: sine}", "viz: {port: 70000}\n")).find("s.yaml:9: viz.port"),
      std::string::npos)
      << refusal(scenario("0.002", "2", "{type: sine}", "viz: {port: 70000}\n"));
  EXPECT_NE(refusal(scenario("0.002", "2", "{type: sine}", "viz: {tf_rate: 0}\n")).find("viz.tf_rate"),
            std::string::npos);
  EXPECT_NE(refusal(scenario("0.002", "2", "{type: sine}", "viz: {prot: 1}\n")).find("viz.prot"),
            std::string::npos);
  const Scenario s = parse_scenario(
      parse_yaml(scenario("0.002", "2", "{type: sine}", "viz: {port: 0, bind: 0.0.0.0, tf_rate: 20}\n"),
                 "s.yaml"),
      "s.yaml", ".");
  ASSERT_TRUE(s.viz);
  EXPECT_EQ(s.viz->port, 0u);
  EXPECT_EQ(s.viz->bind, "0.0.0.0");
  EXPECT_EQ(s.viz->tf_rate, 20.0);
}

TEST(ScenarioChecks, DuplicateKeysAnywhere) {
  EXPECT_EQ(refusal(scenario() + "dt: 0.001\n"),
            "s.yaml:9: dt: duplicate key (first at line 3; YAML keeps only one of them)");
  EXPECT_EQ(
      refusal(scenario("0.002", "2", "{type: sine, frequency: 0.5, frequency: 2}")),
      "s.yaml:8: controller.trajectory.frequency: duplicate key (first at line 8; YAML keeps only one of "
      "them)");
}

TEST(ScenarioChecks, DuplicateControllerNames) {
  const std::string text = scenario("0.002", "2", "{type: sine}") + "";
  std::string two = text;
  two.insert(two.find("  trajectory"), "    - {name: pd, type: pd_gravity, params: {kp: 1, kv: 2}}\n");
  EXPECT_EQ(refusal(two), "s.yaml:8: controller.controllers[1].name: duplicate controller name 'pd'");
}

TEST(ScenarioChecks, ReferenceFiniteAndInRange) {
  const std::string prefix = "s.yaml:8: controller.trajectory: the reference's position of joint 1 at t = ";
  // 2 pi f overflows to inf, and inf * 0 at t = 0 is NaN: every number given is finite, their product not.
  const std::string frequency = refusal(scenario("0.002", "2", "{type: sine, frequency: 1e308}"));
  EXPECT_EQ(frequency.rfind(prefix + "0 s is ", 0), 0u) << frequency;
  EXPECT_NE(frequency.find("nan (finite and within +-1000 rad expected)"), std::string::npos) << frequency;
  // 1e308 sin(pi t): its velocity 1e308 pi overflows at once.
  const std::string amplitude = refusal(scenario("0.002", "2", "{type: sine, amplitude: 1e308}"));
  EXPECT_EQ(amplitude,
            "s.yaml:8: controller.trajectory: the reference's velocity of joint 1 at t = 0 s is inf "
            "(finite and within +-10000 rad/s expected)");
  // Finite everywhere, out of range: 1e6 rad.
  const std::string large = refusal(scenario("0.002", "2", "{type: cosine, offset: 1e6}"));
  EXPECT_EQ(large.rfind(prefix + "0 s is 1e+06", 0), 0u) << large;
  EXPECT_EQ(refusal(scenario() + "plant: {q0: [1e308, 0]}\n"),
            "s.yaml:9: plant.q0[0]: 1e+308 is beyond +-1000 rad");
}

TEST(ScenarioChecks, RecorderTopicsMustBeARegex) {
  EXPECT_EQ(refusal(scenario() + "recorder: {topics: \"([\"}\n")
                .rfind("s.yaml:9: recorder.topics: invalid regular expression '(['", 0),
            0u);
}

TEST(ScenarioChecks, InitialControllerStateMustBeASavedStateOfTheActiveLaw) {
  const std::string adaptive =
      "name: t\nrobot: thesis2link\ndt: 0.002\nduration: 2\ncontroller:\n"
      "  controllers:\n    - {name: a, type: performance_adaptive}\n"
      "initial_controller_state: ";
  const std::string binary = scratch("binary_state");
  {
    std::ofstream out(binary, std::ios::binary);
    out << std::string(
        "\x7f"
        "ELF\x02\x01\x01\0\0\0",
        10);
  }
  EXPECT_EQ(refusal(adaptive + binary + "\n")
                .rfind("s.yaml:8: initial_controller_state: " + binary + ":1: not a saved adaptive state", 0),
            0u)
      << refusal(adaptive + binary + "\n");
  const std::string short_state = scratch("short_state");
  std::ofstream(short_state) << "1\n2\n3\n";
  EXPECT_NE(refusal(adaptive + short_state + "\n").find("3 values do not fit the active controller 'a'"),
            std::string::npos);
  EXPECT_EQ(refusal(adaptive + "/dev/zero\n"),
            "s.yaml:8: initial_controller_state: /dev/zero is not a regular file");
}

TEST(ScenarioChecks, RobotFileOfTheRightKindAndJointCount) {
  EXPECT_EQ(refusal("robot: /dev/null\n" + scenario().substr(scenario().find("dt:"))),
            "s.yaml:1: robot: /dev/null is not a regular file");
  // A chain of 20 revolute joints: a valid URDF, more joints than the messages carry.
  const std::string urdf = scratch("chain20.urdf");
  {
    std::ofstream out(urdf);
    out << "<robot name=\"chain20\">\n<link name=\"l0\"/>\n";
    for (int i = 1; i <= 20; ++i) {
      out << "<link name=\"l" << i << "\"><inertial><mass value=\"1\"/><origin xyz=\"0.1 0 0\"/>"
          << "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" "
             "iyz=\"0\"/></inertial></link>\n"
          << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1
          << "\"/><child link=\"l" << i << "\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>"
          << "<limit effort=\"100\" velocity=\"10\" lower=\"-3\" upper=\"3\"/></joint>\n";
    }
    out << "</robot>\n";
  }
  const std::string text = "robot: " + urdf + "\n" + scenario().substr(scenario().find("dt:"));
  const std::string r = refusal(text);
  EXPECT_EQ(r.rfind("s.yaml:1: robot: ", 0), 0u) << r;
  EXPECT_NE(r.find("20"), std::string::npos) << r;
}

TEST(ScenarioChecks, NestingTooDeepIsRefusedBeforeTheParserRecurses) {
  const std::string deep = "a: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  try {
    (void)parse_yaml(deep, "s.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const YamlError& e) {
    EXPECT_STREQ(e.what(), "s.yaml:1: nested deeper than 100 levels");
  }
}

TEST(ScenarioChecks, AliasExpansionIsBounded) {
  // Each level refers to the previous one ten times: 10^9 nodes when walked, refused after 10^6.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p + ", " + p + ", " + p + ", " + p +
            ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + "]\n";
  }
  try {
    (void)parse_yaml(bomb, "s.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1000000 nodes"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ntvarm::launch
