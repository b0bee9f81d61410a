// plant_node: the Bullet-simulated manipulator on the DDS bus. See ntvarm/plant/plant_node.hpp; its
// configuration: ntvarm/plant/plant_config.hpp (`--config FILE`, or the flags generated from it).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/plant/plant_config.hpp"
#include "ntvarm/plant/plant_node.hpp"

namespace {

namespace p = ntvarm::plant;

p::PlantOptions plant_options(const p::PlantNodeConfig& c) {
  p::PlantOptions o;
  const p::PlantSettings& s = c.settings;
  o.model = ntvarm::load_robot(c.robot);
  o.robot_id = c.robot_id;
  o.node_name = c.name;
  o.mode = p::parse_clock_mode(c.mode);
  o.dt = c.dt;
  o.duration = c.duration;
  o.q0 = s.q0;
  o.qd0 = s.qd0;
  o.torque_limit = s.torque_limit;
  o.source = c.source;
  o.command_relays = c.command_relays;
  o.hold_after = static_cast<int>(s.hold_after);
  o.hold_mode = p::parse_hold_mode(s.hold_mode);
  o.hold_damping = s.hold_damping;
  o.lockstep_timeout = c.lockstep_timeout;
  o.lockstep_wait_limit = c.lockstep_wait_limit;
  o.start_timeout = c.start_timeout;
  o.peers = c.peers;
  o.state_readers = c.state_readers;
  o.command_writers = c.command_writers;
  o.observers = c.observers;
  o.status_every = static_cast<int>(c.status_every);
  o.realtime_priority = static_cast<int>(c.realtime_priority);
  o.state_write_priority = static_cast<int>(c.state_write_priority);
  o.lock_memory = c.lock_memory;
  o.realtime_cpu = static_cast<int>(c.realtime_cpu);
  o.events.payload_changes = s.payload_changes;
  o.events.disturbances = s.disturbances;
  if (s.noise.type != "none") {
    o.events.noise.distribution = p::parse_noise_distribution(s.noise.type);
    o.events.noise.position = s.noise.q;
    o.events.noise.velocity = s.noise.qd;
    o.events.noise.seed = c.seed;
  }
  o.events.validate(o.model.dof());
  const auto n = static_cast<Eigen::Index>(o.model.dof());
  if ((o.q0.size() && o.q0.size() != n) || (o.qd0.size() && o.qd0.size() != n))
    throw std::invalid_argument("q0/qd0 need " + std::to_string(n) + " values");
  o.pauses = c.pauses;
  if (!o.pauses.empty() && o.mode != p::ClockMode::lockstep)
    throw std::invalid_argument("pauses: lockstep only (a realtime run is paced by the wall clock)");
  o.log_path = c.log;
  o.summary_path = c.summary;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"plant_node: Bullet-simulated manipulator publishing joint state and applying joint commands"};
  p::PlantNodeConfig c;
  ntvarm::CommonNodeOptions common;
  common.name = c.name;
  ntvarm::add_common_node_options(app, common);
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "plant");
  const ntvarm::ConfigOptions flags(app, c);
  CLI11_PARSE(app, argc, argv);

  try {
    if (!file.path.empty())
      c = p::read_plant_config(ntvarm::load_yaml_file(file.path), ntvarm::YamlFields(file.path));
    flags.apply(c);
    c.log = ntvarm::restart_output_path(c.log, file.restart);
    c.summary = ntvarm::restart_output_path(c.summary, file.restart);
    if (app.count("--name")) c.name = common.name;
    ntvarm::setup_node_logging(c.name, common.log_level);
    p::PlantOptions o = plant_options(c);
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.topic_remap = common.topic_remap();
    o.participant = common.participant(c.name);
    const p::PlantSummary summary = p::run_plant(o);
    std::printf("%s\n", summary.to_json().c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
