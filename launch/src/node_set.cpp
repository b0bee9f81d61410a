#include "ntvarm/launch/node_set.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "ntvarm/launch/fault_steps.hpp"
#include "ntvarm/launch/placement.hpp"
#include "ntvarm/node/config_archives.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::launch {
namespace {

void write_file(const YAML::Node& node, const std::string& path) {
  std::ofstream out(path);
  out << node << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

// Nodes behind the wire use the wire's side of the relayed topics.
void add_wire_remaps(const Scenario& s, std::vector<std::string>& args) {
  if (!s.wire) return;
  for (const char* topic : {"ntvarm/joint_state", "ntvarm/joint_command"}) {
    args.insert(args.end(), {"--remap", std::string(topic) + "=" + kWirePrefix + topic});
  }
}

// Whether the scenario's recorder records this topic (its readers are then waited for, so the recording
// holds the run from step 0).
bool recorded(const Scenario& s, const std::string& topic) {
  return s.recorder &&
         (s.recorder->topics.empty() || std::regex_match(topic, std::regex(s.recorder->topics)));
}

// The nodes that must get whole what every node writes on the topics they read, by name: the recorder (on
// the topics it records). Each node's READY waits for their readers (node::Observer). The viewer is not
// one: it reads best-effort and shows the newest, by design.
std::vector<std::string> observers(const Scenario& s) {
  if (!s.recorder) return {};
  return {s.recorder->topics.empty() ? std::string("recorder") : "recorder@" + s.recorder->topics};
}

}  // namespace

const char* role_name(NodeRole role) {
  switch (role) {
    case NodeRole::recorder:
      return "recorder";
    case NodeRole::viz:
      return "viz";
    case NodeRole::wire:
      return "wire";
    case NodeRole::estimator:
      return "estimator";
    case NodeRole::controller:
      return "controller";
    case NodeRole::plant:
      return "plant";
  }
  return "?";
}

// At the loop's level each of their samples wakes them and preempts the next hop (about 3 switches per step
// for the recorder); some levels lower they take what arrived in one go. That wins only while the machine
// has CPU to spare: beside CPU-bound work at the launcher's level they get little, and the estimator, which
// the controller awaits every `every` steps, stalls the loop (docs/results/perf-loop-2026-12-22.md).
bool is_background(NodeRole role) {
  return role == NodeRole::estimator || role == NodeRole::recorder || role == NodeRole::viz;
}

std::vector<NodeSpec> node_set(const Scenario& s, const RunFiles& files, const std::string& bin_dir,
                               std::uint32_t domain, const std::vector<int>& cpus) {
  std::vector<NodeSpec> nodes;
  const std::string dom = std::to_string(domain);
  const auto common = [&](std::vector<std::string>& a) {
    a.insert(a.end(), {"--domain", dom});
    if (!files.run_id.empty()) a.insert(a.end(), {"--run-id", files.run_id});
    if (!s.loopback) a.push_back("--no-loopback");
    if (!s.security_dir.empty()) a.insert(a.end(), {"--security", s.security_dir});
  };
  // A node with a file of its own: --config plus the common flags (a restart adds --restart N).
  const auto configured = [&](const char* name, NodeRole role, const char* program, bool stops_by_itself,
                              std::vector<std::string> subcommand = {}) {
    NodeSpec n{name,
               role,
               bin_dir + "/" + program,
               std::move(subcommand),
               stops_by_itself,
               {},
               files.path(std::string(name) + ".yaml")};
    common(n.args);
    n.args.insert(n.args.end(), {"--name", name, "--config", n.config_file});
    return n;
  };
  if (s.recorder) nodes.push_back(configured("recorder", NodeRole::recorder, "recorder", false, {"record"}));
  if (s.viz) nodes.push_back(configured("viz", NodeRole::viz, "viz_node", false));
  if (s.wire) nodes.push_back(configured("wire", NodeRole::wire, "wire_node", true));  // ends with the plant
  if (s.estimator) {
    NodeSpec n = configured("estimator", NodeRole::estimator, "estimator_node", true);
    add_wire_remaps(s, n.args);
    nodes.push_back(std::move(n));
  }
  {
    NodeSpec n = configured("controller", NodeRole::controller, "controller_node", true);
    add_wire_remaps(s, n.args);
    nodes.push_back(std::move(n));
  }
  nodes.push_back(configured("plant", NodeRole::plant, "plant_node", true));
  const std::map<NodeRole, Placement> plan = scenario_placement(s, cpus);
  for (NodeSpec& n : nodes) {
    if (const Placement* p = placement_of(plan, n.role)) n.start_cpus = p->start_cpus;
    if (is_background(n.role)) n.nice = s.background_nice;
  }
  return nodes;
}

YAML::Node controller_file(const Scenario& s, const RunFiles& files, const std::vector<int>& cpus) {
  // A restarted controller blends in from the torque the plant holds with, which it computes from the hold
  // mode: it gets the plant's, so the two cannot disagree (a disagreement is a torque jump at the take-over).
  YAML::Node controller = YAML::Clone(s.controller_yaml);
  if (const YAML::Node given = controller["takeover_hold_mode"];
      given && given.IsScalar() && given.as<std::string>() != s.plant.hold_mode) {
    throw std::invalid_argument("controller.takeover_hold_mode '" + given.as<std::string>() +
                                "' differs from plant.hold_mode '" + s.plant.hold_mode +
                                "' (leave it out: the launcher passes the plant's)");
  }
  controller["takeover_hold_mode"] = s.plant.hold_mode;
  if (s.estimator) controller["estimate_every"] = s.estimator->settings.every;
  controller::ControllerRunConfig run;
  run.robot = s.robot;
  run.mode = s.lockstep ? "lockstep" : "realtime";
  run.duration = s.duration;
  run.log_commands = files.path("commands.csv");
  run.save_state = files.path("controller_state.txt");
  run.load_state = s.initial_controller_state;
  run.summary = files.path("controller_summary.json");
  // Who it takes its loop samples from and waits for, by node name: the plant's states reach it through
  // the wire when there is one, and its first command waits for the readers that must not miss it.
  run.state_writers = {s.wire ? "wire" : "plant"};
  run.command_readers = {s.wire ? "wire" : "plant"};
  if (s.estimator) run.command_readers.push_back("estimator");
  if (recorded(s, s.wire ? std::string(kWirePrefix) + "ntvarm/joint_command" : "ntvarm/joint_command"))
    run.command_readers.push_back("recorder");
  if (s.estimator) run.estimate_writers = {"estimator"};
  run.observers = observers(s);
  if (const Placement* p = placement_of(scenario_placement(s, cpus), NodeRole::controller))
    apply_placement(run, *p);
  // Lockstep: an estimator a fault stops for good stops before its fault step, and the controller goes on
  // from exactly there with the estimate it has (not after estimates it waited for in vain).
  if (s.lockstep && s.estimator && !restarted(s, "estimator")) {
    for (const FaultSpec& f : s.faults) {
      if (f.node != "estimator") continue;
      const std::uint64_t step = fault_step(f.at, s.dt, s.steps());
      if (run.estimator_stop_step == 0 || step < run.estimator_stop_step) run.estimator_stop_step = step;
    }
  }
  for (const auto& kv : write_yaml(run)) controller[kv.first.as<std::string>()] = kv.second;
  return controller;
}

YAML::Node estimator_file(const Scenario& s, const RunFiles& files) {
  estimator::EstimatorNodeConfig c;
  if (s.estimator) c.settings = s.estimator->settings;
  c.robot = s.robot;
  c.name = "estimator";
  c.source = "controller";
  c.dt = s.dt;
  c.duration = s.duration;
  c.log = files.path("estimates.csv");
  c.summary = files.path("estimator_summary.json");
  // Its loop peers by name: states from the plant (or the wire in front of it), commands from the
  // controller, and the controller's estimate reader matched before the first estimate.
  c.state_writers = {s.wire ? "wire" : "plant"};
  c.command_writers = {"controller"};
  c.estimate_readers = {"controller"};
  c.observers = observers(s);
  return write_yaml(c);
}

YAML::Node viz_file(const Scenario& s, const RunFiles& files) {
  viz::VizNodeConfig c;
  if (s.viz) c.settings = *s.viz;
  c.robot = s.robot;
  for (const auto& spec : s.controller.host.controllers) c.controllers.push_back(spec.name);
  c.controller_config = files.path("controller.yaml");
  c.summary = files.path("viz_summary.json");
  return write_yaml(c);
}

YAML::Node plant_file(const Scenario& s, const RunFiles& files, const std::vector<int>& cpus) {
  plant::PlantNodeConfig c;
  c.settings = s.plant;
  c.robot = s.robot;
  c.mode = s.lockstep ? "lockstep" : "realtime";
  c.dt = s.dt;
  c.duration = s.duration;
  c.seed = s.seed;
  c.source = "controller";
  // Step 0 waits for every loop peer's READY, then for this side's endpoints to match theirs (the
  // recorder's too when it records the states).
  c.peers = {"controller"};
  c.state_readers = {"controller"};
  if (s.estimator) {
    c.peers.push_back("estimator");
    c.state_readers.push_back("estimator");
  }
  if (s.wire) {
    c.peers.push_back("wire");
    c.state_readers = {"wire"};
  }
  if (recorded(s, "ntvarm/joint_state")) c.state_readers.push_back("recorder");
  c.command_writers = {s.wire ? "wire" : "controller"};
  c.observers = observers(s);
  // Lockstep: the plant pauses at every fault's step for the launcher to act there (fault_steps.hpp).
  if (s.lockstep) c.pauses = lockstep_pauses(s);
  c.log = files.path("plant.csv");
  c.summary = files.path("plant_summary.json");
  if (const Placement* p = placement_of(scenario_placement(s, cpus), NodeRole::plant)) apply_placement(c, *p);
  return plant::write_plant_config(c);
}

YAML::Node recorder_file(const Scenario& s, const RunFiles& files) {
  recorder::RecordConfig c;
  if (s.recorder) c.settings = *s.recorder;
  // Lockstep: the recorder takes in batches (a lockstep recording's log times carry no timing).
  if (s.lockstep) c.settings.batch_ms = 2;
  c.output = files.path("recording.mcap");
  c.summary = files.path("recorder_summary.json");
  return write_yaml(c);
}

YAML::Node wire_file(const Scenario& s, const RunFiles& files, const std::vector<int>& cpus) {
  // The section's relays as given (wire_node reads their "steps" with this dt); the top level is the
  // launcher's where it decides (mode, dt, seed, prefix, outputs), the section's elsewhere.
  const YAML::Node section = s.wire ? s.wire->config : YAML::Node();
  wire::WireConfig c = wire::parse_wire_config(section, YamlFields("wire"), [&](wire::WireConfig& w) {
    w.name = "wire";
    w.mode = s.lockstep ? wire::Mode::lockstep : wire::Mode::realtime;
    w.dt = s.dt;
    w.seed = s.seed + 1000;
    w.prefix = kWirePrefix;
    w.summary = files.path("wire_summary.json");
    // The far side (readers of its states, writer of its commands) and the plant it waits for, by name.
    w.far_readers = {"controller"};
    if (s.estimator) w.far_readers.push_back("estimator");
    w.far_writers = {"controller"};
    w.plant = "plant";
    w.observers = observers(s);
    if (const Placement* p = placement_of(scenario_placement(s, cpus), NodeRole::wire))
      apply_placement(w, *p);
  });
  YAML::Node node = write_yaml(c);
  if (section && section["relays"]) node["relays"] = YAML::Clone(section["relays"]);
  return node;
}

void write_node_files(const Scenario& s, const RunFiles& files, const std::vector<int>& cpus) {
  write_file(controller_file(s, files, cpus), files.path("controller.yaml"));
  write_file(plant_file(s, files, cpus), files.path("plant.yaml"));
  if (s.estimator) write_file(estimator_file(s, files), files.path("estimator.yaml"));
  if (s.recorder) write_file(recorder_file(s, files), files.path("recorder.yaml"));
  if (s.wire) write_file(wire_file(s, files, cpus), files.path("wire.yaml"));
  if (s.viz) write_file(viz_file(s, files), files.path("viz.yaml"));
}

}  // namespace ntvarm::launch
