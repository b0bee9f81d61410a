// The controller node's YAML configuration: a full file parses; every kind of mistake names file, line, key.
#include <gtest/gtest.h>

#include <string>

#include "ntvarm/controller/node_config.hpp"

namespace ntvarm::controller {
namespace {

TEST(NodeConfig, ParsesAFullFile) {
  const NodeConfig c = parse_node_config(R"(
controllers:
  - name: pd
    type: pd_gravity
    params: {kp: 400, kv: [40, 30]}
  - {name: adaptive, type: performance_adaptive, params: {alpha_m: [0.1, 100, 0.1]}}
  - type: slotine_li
active: adaptive
shadow: [pd]
blend_steps: 150
hold: {kp: 300}
trajectory: {joints: [{type: sine, frequency: 0.5}, {type: cosine, frequency: 2, amplitude: 0.5}]}
estimate_latency_steps: 3
estimate_every: 10
switches:
  - {controller: slotine_li, at_step: 1000, blend_steps: 50}
)",
                                         "test.yaml");
  ASSERT_EQ(c.host.controllers.size(), 3u);
  EXPECT_EQ(c.host.controllers[0].params.at("kv").numbers, (std::vector<double>{40, 30}));
  EXPECT_EQ(c.host.controllers[1].params.at("alpha_m").numbers, (std::vector<double>{0.1, 100, 0.1}));
  EXPECT_EQ(c.host.controllers[2].name, "slotine_li");  // the name defaults to the type
  EXPECT_EQ(c.host.active, "adaptive");
  EXPECT_EQ(c.host.shadow, std::vector<std::string>{"pd"});
  EXPECT_EQ(c.host.blend_steps, 150u);
  EXPECT_EQ(c.host.hold_params.at("kp").numbers, std::vector<double>{300});
  EXPECT_EQ(c.host.estimate_latency_steps, 3u);
  EXPECT_EQ(c.estimate_every, 10u);
  ASSERT_EQ(c.switches.size(), 1u);
  EXPECT_EQ(c.switches[0].at_step, 1000u);
  EXPECT_EQ(c.switches[0].blend_steps, 50u);
  ASSERT_EQ(c.trajectory.size(), 2u);
  const JointwiseTrajectory t = make_trajectory(c.trajectory, 2);
  // q1 = 1 + sin(pi t), q2 = 0.5 (1 - cos(2 pi t)) at t = 0.5: 2 and 1.
  const TrajectoryPoint p = t.at(0.5);
  EXPECT_NEAR(p.q(0), 2.0, 1e-12);
  EXPECT_NEAR(p.q(1), 1.0, 1e-12);
  EXPECT_THROW(make_trajectory(c.trajectory, 3), std::invalid_argument);
}

TEST(NodeConfig, DefaultsAndOneProfileForAllJoints) {
  const NodeConfig c = parse_node_config(
      "controllers: [{type: pd_gravity}]\ntrajectory: {type: hold, value: 0.5}\n", "x.yaml");
  EXPECT_EQ(c.host.active, "pd_gravity");
  EXPECT_EQ(c.host.blend_steps, 0u);
  EXPECT_EQ(c.host.estimate_latency_steps, 1u);
  EXPECT_EQ(c.estimate_every, 0u);
  const JointwiseTrajectory t = make_trajectory(c.trajectory, 3);
  EXPECT_EQ(t.at(1.0).q, Eigen::Vector3d::Constant(0.5));
}

// Each bad file must fail with "<file>:<line>: <key>" in the message.
void expect_error(const std::string& yaml, const std::string& where) {
  try {
    parse_node_config(yaml, "bad.yaml");
    FAIL() << "no error for:\n" << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << "message: " << e.what();
  }
}

TEST(NodeConfig, ErrorsNameFileLineAndKey) {
  expect_error("controllers: [{type: pd_gravity}]\ncolour: red\n", "bad.yaml:2: colour: unknown key");
  expect_error("controllers:\n  - type: pd_gravity\n    gain: 3\n",
               "bad.yaml:3: controllers[0].gain: unknown key");
  expect_error("controllers:\n  - type: pd_gravity\n    params: {kp: fast}\n",
               "bad.yaml:3: controllers[0].params.kp: 'fast' is not a number");
  expect_error("controllers:\n  - type: pd_gravity\n    params: {kp: [1, {a: 2}]}\n",
               "bad.yaml:3: controllers[0].params.kp[1]: expected a number");
  expect_error("controllers:\n  - name: pd\n", "bad.yaml:2: controllers[0].type: missing");
  expect_error("active: pd\n", "bad.yaml:1: controllers: missing");
  expect_error("controllers: []\n", "bad.yaml:1: controllers: expected a non-empty list");
  expect_error("controllers: [{type: pd_gravity}]\nblend_steps: -3\n",
               "bad.yaml:2: blend_steps: expected a non-negative");
  expect_error("controllers: [{type: pd_gravity}]\nblend_steps: 2.5\n", "bad.yaml:2: blend_steps");
  expect_error("controllers: [{type: pd_gravity}]\ntrajectory:\n  type: zigzag\n",
               "bad.yaml:3: trajectory: unknown trajectory type 'zigzag'");
  expect_error("controllers: [{type: pd_gravity}]\ntrajectory:\n  type: sine\n  speed: 2\n",
               "bad.yaml:3: trajectory: profile sine: unknown parameter 'speed'");
  expect_error("controllers: [{type: pd_gravity}]\ntrajectory: {type: sine, frequency: -1}\n",
               "bad.yaml:2: trajectory");
  expect_error("controllers: [{type: pd_gravity}]\nshadow: {a: 1}\n", "bad.yaml:2: shadow: expected a name");
  expect_error(
      "controllers: [{type: pd_gravity}]\nswitches:\n  - {controller: pd_gravity, at_step: 5}\n"
      "  - {controller: pd_gravity, at_step: 5}\n",
      "bad.yaml:4: switches[1].at_step: switches must be in increasing at_step order");
  expect_error("controllers: [{type: pd_gravity}\n", "bad.yaml:");  // malformed YAML
  EXPECT_THROW(load_node_config("/nonexistent/ntvarm.yaml"), ConfigError);
}

TEST(NodeConfig, SwitchesByTimeWithTheShortKeys) {
  const NodeConfig c =
      parse_node_config(R"(controllers: [{name: pd, type: pd_gravity}, {name: ct, type: computed_torque}]
switches: [{at: 3.0, to: ct, blend: 50}, {at: 4.5, to: pd}]
)",
                        "t.yaml");
  ASSERT_EQ(c.switches.size(), 2u);
  EXPECT_EQ(c.switches[0].controller, "ct");
  ASSERT_TRUE(c.switches[0].at_time.has_value());
  EXPECT_EQ(*c.switches[0].at_time, 3.0);
  EXPECT_EQ(c.switches[0].blend_steps, 50u);
  EXPECT_EQ(c.switches[1].blend_steps, 0u);
  const std::string both =
      "controllers: [{name: pd, type: pd_gravity}]\nswitches: [{at: 1, at_step: 5, to: pd}]\n";
  EXPECT_THROW(parse_node_config(both, "t.yaml"), ConfigError);
  const std::string backwards =
      "controllers: [{name: pd, type: pd_gravity}]\nswitches: [{at: 2, to: pd}, {at: 1, to: pd}]\n";
  EXPECT_THROW(parse_node_config(backwards, "t.yaml"), ConfigError);
  const std::string negative = "controllers: [{name: pd, type: pd_gravity}]\nswitches: [{at: -1, to: pd}]\n";
  EXPECT_THROW(parse_node_config(negative, "t.yaml"), ConfigError);
}

}  // namespace
}  // namespace ntvarm::controller
