// plant_node: the Bullet-simulated manipulator on the DDS bus. See ntvarm/plant/plant_node.hpp.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/plant/plant_node.hpp"

namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"plant_node: Bullet-simulated manipulator publishing joint state and applying joint commands"};
  std::string robot = "thesis2link", mode = "lockstep", hold_mode = "gravity", events_file, noise = "none";
  std::vector<double> q0, qd0, torque_limit;
  std::vector<std::string> payload_changes;
  double noise_q = 0.0, noise_qd = 0.0;
  std::uint64_t seed = 1;
  ntvarm::plant::PlantOptions o;
  ntvarm::CommonNodeOptions common;
  common.name = o.node_name;
  ntvarm::add_robot_options(app, robot, o.robot_id);
  ntvarm::add_common_node_options(app, common);
  app.add_option("--command-relay", o.command_relays,
                 "node names that may relay the selected source's commands (repeatable; default: wire)");
  app.add_option("--mode", mode, "lockstep or realtime")->capture_default_str();
  app.add_option("--dt", o.dt, "step [s]")->capture_default_str();
  app.add_option("--duration", o.duration, "simulated time [s]")->capture_default_str();
  app.add_option("--q0", q0, "initial joint positions")->delimiter(',');
  app.add_option("--qd0", qd0, "initial joint velocities")->delimiter(',');
  app.add_option("--torque-limit", torque_limit, "per-joint (or one) torque limit [N m]")->delimiter(',');
  app.add_option("--source", o.source, "accept commands only from this source")->capture_default_str();
  app.add_option("--hold-after", o.hold_after, "periods without a valid command before the safe hold")
      ->capture_default_str();
  app.add_option("--hold-mode", hold_mode, "gravity (gravity compensation + damping) or zero")
      ->capture_default_str();
  app.add_option("--hold-damping", o.hold_damping, "hold damping [N m s/rad]")->capture_default_str();
  app.add_option("--lockstep-timeout", o.lockstep_timeout, "wall time to wait for one command [s]")
      ->capture_default_str();
  app.add_option("--start-timeout", o.start_timeout, "wall time to wait for a controller [s]")
      ->capture_default_str();
  app.add_option("--expect-controllers", o.expect_controllers, "command writers to wait for before step 0")
      ->capture_default_str();
  app.add_option("--start-settle", o.start_settle, "wall time for discovery to settle before step 0 [s]")
      ->capture_default_str();
  app.add_option("--status-every", o.status_every, "steps between status samples")->capture_default_str();
  app.add_option(
         "--rt-priority", o.realtime_priority,
         "realtime mode: SCHED_FIFO priority of the node's threads (0: time-shared); skipped if refused")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option("--state-write-priority", o.state_write_priority,
                 "realtime mode: SCHED_FIFO priority to write the state at (0: the node's)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.realtime_cpu, "realtime mode: bind the node's threads to this CPU (-1: any)")
      ->capture_default_str();
  bool no_mlock = false;
  app.add_flag("--no-mlock", no_mlock, "realtime mode: do not lock the node's memory (mlockall)");
  app.add_option("--events", events_file, "YAML file of plant events");
  app.add_option("--payload-change", payload_changes, "TIME:LINK:MASS (repeatable)");
  app.add_option("--noise", noise, "none, uniform or gaussian")->capture_default_str();
  app.add_option("--noise-q", noise_q, "position noise (half-width or std) [rad]")->capture_default_str();
  app.add_option("--noise-qd", noise_qd, "velocity noise [rad/s]")->capture_default_str();
  app.add_option("--seed", seed, "noise seed")->capture_default_str();
  app.add_option("--summary", o.summary_path, "write the run summary JSON here");
  app.add_option("--log", o.log_path, "write a CSV of every step here");
  CLI11_PARSE(app, argc, argv);

  try {
    o.node_name = common.name;
    ntvarm::setup_node_logging(o.node_name, common.log_level);
    o.model = ntvarm::load_robot(robot);
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.lock_memory = !no_mlock;
    o.topic_remap = common.topic_remap();
    o.participant = common.participant();
    o.mode = ntvarm::plant::parse_clock_mode(mode);
    o.hold_mode = ntvarm::plant::parse_hold_mode(hold_mode);
    o.q0 = to_vector(q0);
    o.qd0 = to_vector(qd0);
    o.torque_limit = to_vector(torque_limit);
    if (!events_file.empty()) o.events = ntvarm::plant::load_plant_events(events_file);
    for (const auto& p : payload_changes)
      o.events.payload_changes.push_back(ntvarm::plant::parse_payload_change(p));
    if (noise != "none") {
      o.events.noise.distribution = ntvarm::plant::parse_noise_distribution(noise);
      o.events.noise.position = noise_q;
      o.events.noise.velocity = noise_qd;
      o.events.noise.seed = seed;
    }
    const auto n = static_cast<Eigen::Index>(o.model.dof());
    if ((o.q0.size() && o.q0.size() != n) || (o.qd0.size() && o.qd0.size() != n)) {
      throw std::invalid_argument("--q0/--qd0 need " + std::to_string(n) + " values");
    }
    if (!(o.dt > 0.0) || !(o.duration >= 0.0))
      throw std::invalid_argument("--dt must be > 0, --duration >= 0");
    const ntvarm::plant::PlantSummary summary = ntvarm::plant::run_plant(o);
    std::printf("%s\n", summary.to_json().c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
