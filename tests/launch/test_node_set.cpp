// The command lines of a scenario's nodes: start order, what each node is told, and the wire's remaps.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "ntvarm/launch/fault_steps.hpp"
#include "ntvarm/launch/node_set.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/plant/plant_config.hpp"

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

// The flags every node takes the same way (add_common_node_options) and --config.
bool only_common_flags(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "record" && i == 0) continue;  // the recorder's subcommand
    if (args[i] == "--no-loopback") continue;
    for (const char* flag : {"--domain", "--run-id", "--security", "--name", "--config"}) {
      if (args[i] == flag && i + 1 < args.size()) {
        ++i;
        goto next;
      }
    }
    return false;
  next:;
  }
  return true;
}

const RunFiles kRun{"/r", ""};

bool has_pair(const std::vector<std::string>& args, const std::string& flag, const std::string& value) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == flag && args[i + 1] == value) return true;
  }
  return false;
}

bool has_scheduling_flag(const std::vector<std::string>& args) {
  for (const char* flag : {"--rt-priority", "--cpu", "--realtime-priority", "--realtime-cpu",
                           "--state-write-priority", "--lock-memory", "--no-lock-memory"}) {
    if (std::find(args.begin(), args.end(), flag) != args.end()) return true;
  }
  return false;
}

TEST(NodeSet, MinimalScenarioIsControllerThenPlant) {
  const auto nodes = node_set(parse(""), kRun, "/b", 17);
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0].role, NodeRole::controller);
  EXPECT_EQ(nodes[1].role, NodeRole::plant);
  EXPECT_EQ(nodes[1].program, "/b/plant_node");
  for (const auto& n : nodes) {
    EXPECT_TRUE(has_pair(n.args, "--domain", "17")) << n.name;
    EXPECT_EQ(std::count(n.args.begin(), n.args.end(), "--remap"), 0) << n.name;
  }
  // The plant takes everything but the common flags from its file.
  EXPECT_TRUE(only_common_flags(nodes[1].args)) << testing::PrintToString(nodes[1].args);
  EXPECT_EQ(nodes[1].config_file, "/r/plant.yaml");
  const YAML::Node plant = plant_file(parse(""), kRun);
  EXPECT_EQ(plant["mode"].as<std::string>(), "lockstep");
  EXPECT_EQ(plant["dt"].as<double>(), 0.001);
  EXPECT_EQ(plant["seed"].as<int>(), 7);
  EXPECT_EQ(plant["source"].as<std::string>(), "controller");
  EXPECT_EQ(plant["log"].as<std::string>(), "/r/plant.csv");
  EXPECT_EQ(plant["summary"].as<std::string>(), "/r/plant_summary.json");
  // The controller takes everything else from its file, which the launcher completes.
  EXPECT_TRUE(has_pair(nodes[0].args, "--config", "/r/controller.yaml"));
  EXPECT_EQ(nodes[0].config_file, "/r/controller.yaml");
  EXPECT_FALSE(has_pair(nodes[0].args, "--mode", "lockstep"));
  const YAML::Node file = controller_file(parse(""), kRun);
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

// The live view is told everything in its file: the section's port, bind and rate, the robot, the hosted
// controllers (its buttons) and the run's controller.yaml (its ghost arm).
TEST(NodeSet, VizGetsItsFile) {
  const Scenario s = parse("viz: {port: 0, tf_rate: 20}\n");
  const auto nodes = node_set(s, kRun, "/b", 3);
  const auto viz =
      std::find_if(nodes.begin(), nodes.end(), [](const NodeSpec& n) { return n.role == NodeRole::viz; });
  ASSERT_NE(viz, nodes.end());
  EXPECT_TRUE(only_common_flags(viz->args)) << testing::PrintToString(viz->args);
  EXPECT_EQ(viz->config_file, "/r/viz.yaml");
  const YAML::Node file = viz_file(s, kRun);
  EXPECT_EQ(file["port"].as<int>(), 0);
  EXPECT_EQ(file["bind"].as<std::string>(), "127.0.0.1");
  EXPECT_EQ(file["tf_rate"].as<double>(), 20.0);
  EXPECT_EQ(file["robot"].as<std::string>(), "thesis2link");
  EXPECT_EQ(file["controllers"].as<std::vector<std::string>>(), std::vector<std::string>{"pd_gravity"});
  EXPECT_EQ(file["controller_config"].as<std::string>(), "/r/controller.yaml");
  EXPECT_EQ(file["summary"].as<std::string>(), "/r/viz_summary.json");
}

TEST(NodeSet, FullSetStartsInOrderAndPutsControllerAndEstimatorBehindTheWire) {
  const auto nodes = node_set(parse("estimator: {every: 5, method: qr}\nrecorder: {}\nwire: {}\nplant: "
                                    "{noise: {type: uniform, q: 0.01}}\n"),
                              kRun, "/b", 3);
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
  const YAML::Node estimator = estimator_file(full, kRun);
  EXPECT_EQ(estimator["every"].as<int>(), 5);
  EXPECT_EQ(estimator["method"].as<std::string>(), "qr");
  EXPECT_EQ(estimator["dt"].as<double>(), full.dt);
  EXPECT_EQ(estimator["log"].as<std::string>(), "/r/estimates.csv");
  EXPECT_EQ(controller_file(full, kRun)["estimate_every"].as<int>(), 5);
  for (const auto* n : {&nodes[0], &nodes[1], &nodes[4]})
    EXPECT_TRUE(only_common_flags(n->args)) << n->name << ": " << testing::PrintToString(n->args);
  // Behind the wire, the estimator and the controller differ from the others by their remaps only: whom
  // they take loop samples from and wait for is in their files, by name.
  for (const auto* n : {&nodes[2], &nodes[3]}) {
    std::vector<std::string> args = n->args;
    for (auto it = args.begin(); it != args.end();) it = *it == "--remap" ? args.erase(it, it + 2) : it + 1;
    EXPECT_TRUE(only_common_flags(args)) << n->name << ": " << testing::PrintToString(n->args);
  }
  const auto names = [](const YAML::Node& list) { return list.as<std::vector<std::string>>(); };
  using Names = std::vector<std::string>;
  EXPECT_EQ(names(estimator["state_writers"]), Names{"wire"});
  EXPECT_EQ(names(estimator["command_writers"]), Names{"controller"});
  EXPECT_EQ(names(estimator["estimate_readers"]), Names{"controller"});
  const YAML::Node controller = controller_file(full, kRun);
  EXPECT_EQ(names(controller["state_writers"]), Names{"wire"});
  EXPECT_EQ(names(controller["estimate_writers"]), Names{"estimator"});
  EXPECT_EQ(names(controller["command_readers"]), (Names{"wire", "estimator", "recorder"}));
  EXPECT_EQ(controller["estimate_give_up_after"].as<int>(), 0);
  EXPECT_EQ(controller["estimator_stop_step"].as<int>(), 0);
  // A tolerated estimator a fault kills: the controller is told the fault's step (no timing-based give-up).
  const Scenario tolerated = parse(
      "estimator: {every: 5}\nsupervise: {tolerate: [estimator]}\nfaults: [{kill: estimator, at: 0.5}]\n");
  const YAML::Node tolerant = controller_file(tolerated, kRun);
  EXPECT_EQ(tolerant["estimate_give_up_after"].as<int>(), 0);
  EXPECT_EQ(tolerant["estimator_stop_step"].as<std::uint64_t>(),
            fault_step(0.5, tolerated.dt, tolerated.steps()));
  EXPECT_GT(tolerant["estimator_stop_step"].as<std::uint64_t>(), 0u);
  EXPECT_EQ(names(tolerant["state_writers"]), Names{"plant"});
  EXPECT_EQ(names(tolerant["command_readers"]), (Names{"plant", "estimator"}));
  const YAML::Node plant = plant_file(parse("plant: {noise: {type: uniform, q: 0.01}}\n"), kRun);
  EXPECT_EQ(plant["noise"]["type"].as<std::string>(), "uniform");
  EXPECT_EQ(plant["noise"]["q"].as<double>(), 0.01);
  const YAML::Node recorder = recorder_file(full, kRun);
  EXPECT_EQ(recorder["output"].as<std::string>(), "/r/recording.mcap");
  EXPECT_EQ(recorder["topics"].as<std::string>(), "ntvarm/.*|wire/.*");
  EXPECT_EQ(recorder["summary"].as<std::string>(), "/r/recorder_summary.json");
  const YAML::Node wire = wire_file(full, kRun);
  EXPECT_EQ(wire["mode"].as<std::string>(), "lockstep");
  EXPECT_EQ(wire["dt"].as<double>(), full.dt);
  EXPECT_EQ(wire["seed"].as<int>(), 1007);
  EXPECT_EQ(wire["prefix"].as<std::string>(), "wire/");
  EXPECT_EQ(wire["summary"].as<std::string>(), "/r/wire_summary.json");
}

TEST(NodeSet, TheControllerIsToldThePlantsHoldModeForItsTakeOver) {
  namespace fs = std::filesystem;
  const RunFiles files{
      (fs::temp_directory_path() / ("ntvarm_node_files_" + std::to_string(::getpid()))).string(), ""};
  fs::create_directories(files.dir);
  write_node_files(parse("plant: {hold_mode: zero}\n"), files);
  EXPECT_EQ(YAML::LoadFile(files.path("controller.yaml"))["takeover_hold_mode"].as<std::string>(), "zero");
  // The plant's default (gravity) when the scenario names no hold mode.
  write_node_files(parse(""), files);
  EXPECT_EQ(YAML::LoadFile(files.path("controller.yaml"))["takeover_hold_mode"].as<std::string>(), "gravity");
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

// A realtime scenario's `scheduling` places the node set as bench_loop --full measured it: the priorities and
// CPUs go into the nodes' files, the start CPUs into how they are started, nothing onto their command lines;
// without it the nodes keep their own defaults.
TEST(NodeSet, SchedulingPlacesTheRealtimeNodeSet) {
  const std::string full = "estimator: {}\nrecorder: {}\nwire: {}\nmode: realtime\n";
  const Scenario scheduled = parse(full + "scheduling: {priority: 50, placement: shared}\n");
  const std::vector<int> cpus{0, 1};
  const auto nodes = node_set(scheduled, kRun, "/b", 3, cpus);
  ASSERT_EQ(nodes.size(), 5u);
  const NodeSpec &recorder = nodes[0], &wire = nodes[1], &estimator = nodes[2];
  EXPECT_EQ(wire.start_cpus, std::vector<int>{1});
  EXPECT_EQ(estimator.start_cpus, std::vector<int>{0});
  EXPECT_EQ(recorder.start_cpus, std::vector<int>{0});
  for (const NodeSpec& n : nodes) EXPECT_FALSE(has_scheduling_flag(n.args)) << n.name;
  const YAML::Node plant = plant_file(scheduled, kRun, cpus);
  EXPECT_EQ(plant["realtime_priority"].as<int>(), 52);
  EXPECT_EQ(plant["realtime_cpu"].as<int>(), 1);
  EXPECT_EQ(plant["state_write_priority"].as<int>(), 49);
  EXPECT_TRUE(plant["lock_memory"].as<bool>());
  EXPECT_EQ(wire_file(scheduled, kRun, cpus)["realtime_priority"].as<int>(), 51);
  const YAML::Node controller = controller_file(scheduled, kRun, cpus);
  EXPECT_EQ(controller["realtime_priority"].as<int>(), 50);
  EXPECT_EQ(controller["realtime_cpu"].as<int>(), 1);

  const Scenario unscheduled = parse(full);
  for (const NodeSpec& n : node_set(unscheduled, kRun, "/b", 3, cpus)) {
    EXPECT_FALSE(has_scheduling_flag(n.args)) << n.name;
    EXPECT_TRUE(n.start_cpus.empty()) << n.name;
  }
  // The nodes' own defaults: the plant alone at SCHED_FIFO 70 (docs/realtime.md), the others time-shared.
  const plant::PlantNodeConfig plant_defaults;
  EXPECT_EQ(plant_file(unscheduled, kRun, cpus)["realtime_priority"].as<std::uint64_t>(),
            plant_defaults.realtime_priority);
  EXPECT_EQ(plant_file(unscheduled, kRun, cpus)["realtime_cpu"].as<int>(), -1);
  EXPECT_EQ(wire_file(unscheduled, kRun, cpus)["realtime_priority"].as<int>(), 0);
  EXPECT_EQ(controller_file(unscheduled, kRun, cpus)["realtime_priority"].as<int>(), 0);
  EXPECT_EQ(controller_file(unscheduled, kRun, cpus)["realtime_cpu"].as<int>(), -1);
}

// With background_nice the nodes outside the loop start that many levels below the launcher, the loop's
// nodes at its level; by default (0) every node starts at the launcher's level.
TEST(NodeSet, TheNodesOutsideTheLoopStartBelowIt) {
  const std::string full = "estimator: {}\nrecorder: {}\nwire: {}\nviz: {port: 0}\n";
  const std::map<NodeRole, bool> background{{NodeRole::estimator, true},   {NodeRole::recorder, true},
                                            {NodeRole::viz, true},         {NodeRole::wire, false},
                                            {NodeRole::controller, false}, {NodeRole::plant, false}};
  const auto by_default = node_set(parse(full), kRun, "/b", 3);
  ASSERT_EQ(by_default.size(), background.size());
  for (const NodeSpec& n : by_default) EXPECT_EQ(n.nice, 0) << n.name;
  for (const int level : {10, 19}) {
    for (const NodeSpec& n :
         node_set(parse(full + "background_nice: " + std::to_string(level) + "\n"), kRun, "/b", 3))
      EXPECT_EQ(n.nice, background.at(n.role) ? level : 0) << n.name;
  }
  EXPECT_THROW(parse(full + "background_nice: 20\n"), std::invalid_argument);
  EXPECT_THROW(parse(full + "background_nice: -1\n"), std::invalid_argument);
}

// Lockstep faults: the plant is told to pause at each fault's step (the first step k with k dt >= at) and at
// each restart's (at + down), naming the node stopped at the first and the node that rejoins at the second;
// a realtime plant is told none.
TEST(NodeSet, LockstepFaultStepsArePlantPauses) {
  EXPECT_EQ(fault_step(1.0, 0.002, 2000), 500u);
  EXPECT_EQ(fault_step(0.0, 0.002, 2000), 0u);
  EXPECT_EQ(fault_step(1.0001, 0.002, 2000), 501u);
  EXPECT_EQ(fault_step(0.3, 0.1, 40), 3u);  // 0.3 / 0.1 is 2.9999999999999996
  EXPECT_EQ(fault_step(3.9999999999, 0.002, 2000), 1999u);
  const std::string faults =
      "supervise: {restart: [controller], tolerate: [recorder]}\nrecorder: {}\nfaults:\n"
      "  - {kill: controller, at: 0.5, down: 0.01}\n  - {kill: recorder, at: 0.25}\n"
      "  - {kill: controller, at: 1.5}\n";
  const YAML::Node file = plant_file(parse("mode: lockstep\n" + faults), kRun);
  const plant::PlantNodeConfig c = plant::read_plant_config(file, YamlFields("plant.yaml"));
  ASSERT_EQ(c.pauses.size(), 4u) << file;
  EXPECT_EQ(c.pauses[0].step, 250u);
  EXPECT_TRUE(c.pauses[0].rejoin.empty());  // the recorder is tolerated, not restarted
  EXPECT_EQ(c.pauses[0].stops, std::vector<std::string>{"recorder"});
  EXPECT_EQ(c.pauses[1].step, 500u);
  EXPECT_TRUE(c.pauses[1].rejoin.empty());  // down 0.01 s: dead for 10 steps
  EXPECT_EQ(c.pauses[1].stops, std::vector<std::string>{"controller"});
  EXPECT_EQ(c.pauses[2].step, 510u);
  EXPECT_EQ(c.pauses[2].rejoin, std::vector<std::string>{"controller"});
  EXPECT_TRUE(c.pauses[2].stops.empty());
  EXPECT_EQ(c.pauses[3].step, 1500u);  // down 0: restarted within the same pause
  EXPECT_EQ(c.pauses[3].rejoin, std::vector<std::string>{"controller"});
  EXPECT_EQ(c.pauses[3].stops, std::vector<std::string>{"controller"});
  EXPECT_FALSE(plant_file(parse("mode: realtime\n" + faults), kRun)["pauses"]);
}

TEST(NodeSet, DownNeedsARestartedNodeWithinTheRun) {
  const auto refusal = [](const std::string& extra) {
    try {
      (void)parse(extra);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("faults: [{kill: controller, at: 1.0, down: 0.1}]\n")
                .find("faults[0].down: only for a node in supervise.restart"),
            std::string::npos);
  EXPECT_NE(refusal("supervise: {restart: [controller]}\nfaults: [{kill: controller, at: 1.0, down: 1.0}]\n")
                .find("faults[0].down: must be >= 0 with at + down < duration"),
            std::string::npos);
  EXPECT_NE(refusal("supervise: {restart: [controller]}\nfaults: [{kill: controller, at: 1.0, down: -1}]\n")
                .find("faults[0].down"),
            std::string::npos);
}

// The plant's own file: pauses in increasing step order.
TEST(NodeSet, PlantPausesMustIncrease) {
  const YAML::Node file = YAML::Load("pauses: [{step: 5}, {step: 5}]\n");
  try {
    (void)plant::read_plant_config(file, YamlFields("plant.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("pauses[1].step: steps must increase"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ntvarm::launch
