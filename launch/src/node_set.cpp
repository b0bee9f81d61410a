#include "ntvarm/launch/node_set.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ntvarm/launch/placement.hpp"
#include "ntvarm/node/config_archives.hpp"

namespace ntvarm::launch {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string joined(const std::vector<double>& v) {
  std::string out;
  for (double x : v) {
    if (!out.empty()) out += ',';
    out += number(x);
  }
  return out;
}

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

// Who each node takes its loop samples from and waits for, by node name: the plant's states and the
// controller's commands reach the nodes behind a wire through the wire.
void add_peer_args(const Scenario& s, NodeRole role, std::vector<std::string>& args) {
  const std::string state_source = s.wire ? "wire" : "plant";
  if (role == NodeRole::controller) {
    std::string readers = s.wire ? "wire" : "plant";
    if (s.estimator) readers += ",estimator";
    args.insert(args.end(), {"--state-writers", state_source, "--command-readers", readers});
    if (s.estimator) args.insert(args.end(), {"--estimate-writers", "estimator"});
    // A scenario that goes on without a dead estimator (supervise.tolerate) lets the controller go on with
    // its last estimate after three awaited estimates did not come; the run then says it is timing-dependent.
    const auto& tolerated = s.supervise.tolerate;
    if (s.estimator && std::find(tolerated.begin(), tolerated.end(), "estimator") != tolerated.end()) {
      args.insert(args.end(), {"--estimate-give-up-after", "3"});
    }
  }
  if (role == NodeRole::estimator) {
    args.insert(args.end(), {"--state-writers", state_source, "--command-writers", "controller",
                             "--estimate-readers", "controller"});
  }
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

std::vector<NodeSpec> node_set(const Scenario& s, const RunFiles& files, const std::string& bin_dir,
                               std::uint32_t domain, const std::vector<int>& cpus) {
  std::vector<NodeSpec> nodes;
  const std::string dom = std::to_string(domain);
  const std::string mode = s.lockstep ? "lockstep" : "realtime";
  const auto common = [&](std::vector<std::string>& a) {
    a.insert(a.end(), {"--domain", dom});
    if (!files.run_id.empty()) a.insert(a.end(), {"--run-id", files.run_id});
    if (!s.loopback) a.push_back("--no-loopback");
    if (!s.security_dir.empty()) a.insert(a.end(), {"--security", s.security_dir});
  };
  if (s.recorder) {
    NodeSpec n{"recorder", NodeRole::recorder, bin_dir + "/recorder", {"record"}, false, {}, {}};
    n.args.insert(n.args.end(), {"-o", files.path("recording.mcap"), "--topics", s.recorder->topics,
                                 "--compression", s.recorder->compression, "--domain", dom, "--summary",
                                 files.path("recorder_summary.json")});
    if (!s.loopback) n.args.insert(n.args.begin(), "--no-loopback");
    if (!files.run_id.empty()) n.args.insert(n.args.end(), {"--run-id", files.run_id});
    if (!s.security_dir.empty())
      n.args.insert(n.args.end(), {"--name", "recorder", "--security", s.security_dir});
    // Lockstep: the recorder takes in batches (a lockstep recording's log times carry no timing).
    if (s.lockstep) n.args.insert(n.args.end(), {"--batch-ms", "2"});
    nodes.push_back(std::move(n));
  }
  if (s.viz) {
    NodeSpec n{"viz", NodeRole::viz, bin_dir + "/viz_node", {}, false, {}, {}};
    common(n.args);
    std::string controllers;
    for (const auto& c : s.controller.host.controllers)
      controllers += (controllers.empty() ? "" : ",") + c.name;
    n.args.insert(n.args.end(), {"--name", "viz", "--port", std::to_string(s.viz->port), "--bind",
                                 s.viz->bind, "--robot", s.robot, "--controllers", controllers, "--tf-rate",
                                 number(s.viz->tf_rate), "--controller-config", files.path("controller.yaml"),
                                 "--summary", files.path("viz_summary.json")});
    nodes.push_back(std::move(n));
  }
  if (s.wire) {
    NodeSpec n{"wire", NodeRole::wire, bin_dir + "/wire_node", {}, true, {},
               {}};  // ends when the plant finishes
    common(n.args);
    n.args.insert(n.args.end(), {"--name", "wire", "--mode", mode, "--dt", number(s.dt), "--config",
                                 files.path("wire.yaml"), "--seed", std::to_string(s.seed + 1000), "--prefix",
                                 kWirePrefix, "--summary", files.path("wire_summary.json")});
    nodes.push_back(std::move(n));
  }
  if (s.estimator) {
    NodeSpec n{"estimator", NodeRole::estimator, bin_dir + "/estimator_node", {}, true, {}, {}};
    common(n.args);
    n.args.insert(n.args.end(), {"--name", "estimator", "--config", files.path("estimator.yaml")});
    add_peer_args(s, NodeRole::estimator, n.args);
    add_wire_remaps(s, n.args);
    n.config_file = files.path("estimator.yaml");
    nodes.push_back(std::move(n));
  }
  {
    NodeSpec n{"controller", NodeRole::controller, bin_dir + "/controller_node", {}, true, {}, {}};
    common(n.args);
    n.args.insert(n.args.end(), {"--name", "controller", "--config", files.path("controller.yaml")});
    add_peer_args(s, NodeRole::controller, n.args);
    add_wire_remaps(s, n.args);
    n.config_file = files.path("controller.yaml");
    nodes.push_back(std::move(n));
  }
  {
    NodeSpec n{"plant", NodeRole::plant, bin_dir + "/plant_node", {}, true, {}, {}};
    common(n.args);
    const PlantSpec& p = s.plant;
    n.args.insert(n.args.end(), {"--name",
                                 "plant",
                                 "--robot",
                                 s.robot,
                                 "--mode",
                                 mode,
                                 "--dt",
                                 number(s.dt),
                                 "--duration",
                                 number(s.duration),
                                 "--source",
                                 "controller",
                                 "--seed",
                                 std::to_string(s.seed),
                                 "--log",
                                 files.path("plant.csv"),
                                 "--summary",
                                 files.path("plant_summary.json"),
                                 "--expect-controllers",
                                 "1"});
    if (!p.q0.empty()) n.args.insert(n.args.end(), {"--q0", joined(p.q0)});
    if (!p.qd0.empty()) n.args.insert(n.args.end(), {"--qd0", joined(p.qd0)});
    if (!p.torque_limit.empty()) n.args.insert(n.args.end(), {"--torque-limit", joined(p.torque_limit)});
    if (p.hold_after) n.args.insert(n.args.end(), {"--hold-after", std::to_string(*p.hold_after)});
    if (!p.hold_mode.empty()) n.args.insert(n.args.end(), {"--hold-mode", p.hold_mode});
    if (p.noise != "none") {
      n.args.insert(n.args.end(),
                    {"--noise", p.noise, "--noise-q", number(p.noise_q), "--noise-qd", number(p.noise_qd)});
    }
    for (const PayloadChangeSpec& c : p.payload_changes) {
      n.args.insert(n.args.end(), {"--payload-change",
                                   number(c.time) + ":" + std::to_string(c.link) + ":" + number(c.mass)});
    }
    if (!p.disturbances.empty()) n.args.insert(n.args.end(), {"--events", files.path("plant_events.yaml")});
    nodes.push_back(std::move(n));
  }
  if (s.scheduling) {
    const std::map<NodeRole, Placement> plan = realtime_placement(
        s.scheduling->placement, s.scheduling->priority, cpus.empty() ? usable_cpus() : cpus);
    // The viewer is time-shared where the recorder is.
    for (NodeSpec& n : nodes)
      apply_placement(n, plan.at(n.role == NodeRole::viz ? NodeRole::recorder : n.role));
  }
  return nodes;
}

YAML::Node controller_file(const Scenario& s, const RunFiles& files) {
  // A restarted controller blends in from the torque the plant holds with, which it computes from the hold
  // mode: it gets the plant's, so the two cannot disagree (a disagreement is a torque jump at the take-over).
  YAML::Node controller = YAML::Clone(s.controller_yaml);
  if (!s.plant.hold_mode.empty()) {
    if (const YAML::Node given = controller["takeover_hold_mode"];
        given && given.IsScalar() && given.as<std::string>() != s.plant.hold_mode) {
      throw std::invalid_argument("controller.takeover_hold_mode '" + given.as<std::string>() +
                                  "' differs from plant.hold_mode '" + s.plant.hold_mode +
                                  "' (leave it out: the launcher passes the plant's)");
    }
    controller["takeover_hold_mode"] = s.plant.hold_mode;
  }
  if (s.estimator) controller["estimate_every"] = s.estimator->settings.every;
  controller::ControllerRunConfig run;
  run.robot = s.robot;
  run.mode = s.lockstep ? "lockstep" : "realtime";
  run.duration = s.duration;
  run.log_commands = files.path("commands.csv");
  run.save_state = files.path("controller_state.txt");
  run.load_state = s.initial_controller_state;
  run.summary = files.path("controller_summary.json");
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
  return write_yaml(c);
}

void write_node_files(const Scenario& s, const RunFiles& files) {
  write_file(controller_file(s, files), files.path("controller.yaml"));
  if (s.estimator) write_file(estimator_file(s, files), files.path("estimator.yaml"));
  if (s.wire) write_file(s.wire->config, files.path("wire.yaml"));
  if (!s.plant.disturbances.empty()) {
    YAML::Node events;
    for (const DisturbanceSpec& d : s.plant.disturbances) {
      YAML::Node item;
      item["start"] = d.start;
      item["stop"] = d.stop;
      item["frequency"] = d.frequency;
      for (double a : d.amplitude) item["amplitude"].push_back(a);
      events["disturbances"].push_back(item);
    }
    write_file(events, files.path("plant_events.yaml"));
  }
}

}  // namespace ntvarm::launch
