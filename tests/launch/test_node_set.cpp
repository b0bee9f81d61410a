// The command lines of a scenario's nodes: start order, what each node is told, and the wire's remaps.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "ntvarm/launch/node_set.hpp"

namespace ntvarm::launch {
namespace {

Scenario parse(const std::string& extra) {
  return parse_scenario(YAML::Load(R"(name: t
robot: thesis2link
dt: 0.001
duration: 2
seed: 7
controller: {controllers: [{type: pd_gravity}]}
)" + extra),
                        "s.yaml", ".");
}

bool has_pair(const std::vector<std::string>& args, const std::string& flag, const std::string& value) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == flag && args[i + 1] == value) return true;
  }
  return false;
}

TEST(NodeSet, MinimalScenarioIsControllerThenPlant) {
  const auto nodes = node_set(parse(""), RunFiles{"/r"}, "/b", 17);
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0].role, NodeRole::controller);
  EXPECT_EQ(nodes[1].role, NodeRole::plant);
  EXPECT_EQ(nodes[1].program, "/b/plant_node");
  for (const auto& n : nodes) {
    EXPECT_TRUE(has_pair(n.args, "--domain", "17")) << n.name;
    EXPECT_EQ(std::count(n.args.begin(), n.args.end(), "--remap"), 0) << n.name;
  }
  EXPECT_TRUE(has_pair(nodes[1].args, "--mode", "lockstep"));
  EXPECT_TRUE(has_pair(nodes[1].args, "--dt", "0.001"));
  EXPECT_TRUE(has_pair(nodes[1].args, "--seed", "7"));
  EXPECT_TRUE(has_pair(nodes[1].args, "--source", "controller"));
  // The controller takes everything else from its file, which the launcher completes.
  EXPECT_TRUE(has_pair(nodes[0].args, "--config", "/r/controller.yaml"));
  EXPECT_EQ(nodes[0].config_file, "/r/controller.yaml");
  EXPECT_FALSE(has_pair(nodes[0].args, "--mode", "lockstep"));
  const YAML::Node file = controller_file(parse(""), RunFiles{"/r"});
  EXPECT_EQ(file["mode"].as<std::string>(), "lockstep");
  EXPECT_EQ(file["log_commands"].as<std::string>(), "/r/commands.csv");
  EXPECT_EQ(file["summary"].as<std::string>(), "/r/controller_summary.json");
  EXPECT_EQ(file["save_state"].as<std::string>(), "/r/controller_state.txt");
  EXPECT_EQ(file["robot"].as<std::string>(), "thesis2link");
  EXPECT_FALSE(file["estimate_every"]);
  // It reads back as the node would read it, with the section's controllers.
  const controller::NodeConfig read = controller::parse_node_config(file, "controller.yaml", "");
  EXPECT_EQ(read.run.duration, parse("").duration);
  EXPECT_EQ(read.host.controllers.size(), parse("").controller.host.controllers.size());
}

TEST(NodeSet, FullSetStartsInOrderAndPutsControllerAndEstimatorBehindTheWire) {
  const auto nodes = node_set(parse("estimator: {every: 5, method: qr}\nrecorder: {}\nwire: {}\nplant: "
                                    "{noise: {type: uniform, q: 0.01}}\n"),
                              RunFiles{"/r"}, "/b", 3);
  ASSERT_EQ(nodes.size(), 5u);
  const std::vector<NodeRole> order{NodeRole::recorder, NodeRole::wire, NodeRole::estimator,
                                    NodeRole::controller, NodeRole::plant};
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(nodes[i].role, order[i]) << i;
  for (const auto* n : {&nodes[2], &nodes[3]}) {
    EXPECT_TRUE(has_pair(n->args, "--remap", "ntvarm/joint_state=wire/ntvarm/joint_state")) << n->name;
    EXPECT_TRUE(has_pair(n->args, "--remap", "ntvarm/joint_command=wire/ntvarm/joint_command")) << n->name;
  }
  EXPECT_EQ(std::count(nodes[4].args.begin(), nodes[4].args.end(), "--remap"), 0);
  EXPECT_TRUE(has_pair(nodes[2].args, "--config", "/r/estimator.yaml"));
  const Scenario full = parse("estimator: {every: 5, method: qr}\nrecorder: {}\nwire: {}\n");
  const YAML::Node estimator = estimator_file(full, RunFiles{"/r"});
  EXPECT_EQ(estimator["every"].as<int>(), 5);
  EXPECT_EQ(estimator["method"].as<std::string>(), "qr");
  EXPECT_EQ(estimator["dt"].as<double>(), full.dt);
  EXPECT_EQ(estimator["log"].as<std::string>(), "/r/estimates.csv");
  EXPECT_EQ(controller_file(full, RunFiles{"/r"})["estimate_every"].as<int>(), 5);
  EXPECT_TRUE(has_pair(nodes[4].args, "--noise", "uniform"));
  EXPECT_TRUE(has_pair(nodes[4].args, "--noise-q", "0.01"));
  EXPECT_TRUE(has_pair(nodes[0].args, "-o", "/r/recording.mcap"));
}

TEST(NodeSet, TheControllerIsToldThePlantsHoldModeForItsTakeOver) {
  namespace fs = std::filesystem;
  const RunFiles files{
      (fs::temp_directory_path() / ("ntvarm_node_files_" + std::to_string(::getpid()))).string()};
  fs::create_directories(files.dir);
  write_node_files(parse("plant: {hold_mode: zero}\n"), files);
  EXPECT_EQ(YAML::LoadFile(files.path("controller.yaml"))["takeover_hold_mode"].as<std::string>(), "zero");
  // Left to the controller's default (gravity, the plant's default) when the scenario names no hold mode.
  write_node_files(parse(""), files);
  EXPECT_FALSE(YAML::LoadFile(files.path("controller.yaml"))["takeover_hold_mode"]);
  // A controller told otherwise would blend from a torque the plant does not apply.
  const Scenario conflicting = parse_scenario(YAML::Load(R"(name: t
robot: thesis2link
dt: 0.001
duration: 2
controller: {controllers: [{type: pd_gravity}], takeover_hold_mode: gravity}
plant: {hold_mode: zero}
)"),
                                              "s.yaml", ".");
  EXPECT_THROW(write_node_files(conflicting, files), std::invalid_argument);
  fs::remove_all(files.dir);
}

// A realtime scenario's `scheduling` places the node set as bench_loop --full measured it; without it the
// nodes keep their own defaults.
TEST(NodeSet, SchedulingPlacesTheRealtimeNodeSet) {
  const std::string full = "estimator: {}\nrecorder: {}\nwire: {}\nmode: realtime\n";
  const auto nodes = node_set(parse(full + "scheduling: {priority: 50, placement: shared}\n"), RunFiles{"/r"},
                              "/b", 3, {0, 1});
  ASSERT_EQ(nodes.size(), 5u);
  const NodeSpec &recorder = nodes[0], &wire = nodes[1], &estimator = nodes[2], &controller = nodes[3],
                 &plant = nodes[4];
  EXPECT_TRUE(has_pair(plant.args, "--rt-priority", "52"));
  EXPECT_TRUE(has_pair(plant.args, "--cpu", "1"));
  EXPECT_TRUE(has_pair(plant.args, "--state-write-priority", "49"));
  EXPECT_TRUE(has_pair(wire.args, "--rt-priority", "51"));
  EXPECT_EQ(wire.start_cpus, std::vector<int>{1});
  EXPECT_TRUE(has_pair(controller.args, "--rt-priority", "50"));
  EXPECT_TRUE(has_pair(controller.args, "--cpu", "1"));
  EXPECT_EQ(estimator.start_cpus, std::vector<int>{0});
  EXPECT_EQ(recorder.start_cpus, std::vector<int>{0});

  for (const NodeSpec& n : node_set(parse(full), RunFiles{"/r"}, "/b", 3, {0, 1})) {
    EXPECT_EQ(std::count(n.args.begin(), n.args.end(), "--rt-priority"), 0) << n.name;
    EXPECT_EQ(std::count(n.args.begin(), n.args.end(), "--cpu"), 0) << n.name;
    EXPECT_TRUE(n.start_cpus.empty()) << n.name;
  }
}

}  // namespace
}  // namespace ntvarm::launch
