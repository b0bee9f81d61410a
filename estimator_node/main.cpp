// estimator_node: the self-tuning estimator of one robot on the DDS bus. See
// ntvarm/estimator/estimator_node.hpp; its configuration: ntvarm/estimator/estimator_config.hpp
// (`--config FILE`, or the flags generated from it).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "ntvarm/estimator/estimator_config.hpp"
#include "ntvarm/estimator/estimator_node.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/node/summary_file.hpp"

namespace {

namespace e = ntvarm::estimator;

e::NodeOptions estimator_options(const e::EstimatorNodeConfig& c) {
  e::NodeOptions o;
  const e::EstimatorSettings& s = c.settings;
  o.model = ntvarm::load_robot(c.robot);
  o.robot_id = c.robot_id;
  o.node_name = c.name;
  o.source = c.source;
  o.dt = c.dt;
  o.duration = c.duration;
  o.best_effort_inputs = c.best_effort;
  o.log_path = c.log;
  o.every = s.every;
  o.method = s.method;
  o.lambda = s.lambda;
  o.directional = s.forgetting == "directional";
  o.excitation_threshold = s.excitation_threshold;
  o.gradient_gain = s.gain;
  o.sigma = s.sigma;
  o.warmup_samples = s.warmup;
  o.unknown_links.assign(s.unknown_links.begin(), s.unknown_links.end());
  o.planar = s.planar == "true" || (s.planar == "auto" && c.robot == "thesis2link");
  o.projection = s.projection;
  o.initial_from_model = s.initial_from_model;
  o.state_writers = c.state_writers;
  o.command_writers = c.command_writers;
  o.estimate_readers = c.estimate_readers;
  o.max_step_gap = c.max_step_gap;
  o.observers = c.observers;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"estimator_node: estimates the inertial parameters of a robot's unknown links on the DDS bus"};
  e::EstimatorNodeConfig c;
  ntvarm::CommonNodeOptions common;
  common.name = c.name;
  common.name_help = "node name, also the estimates' estimator field";
  ntvarm::add_common_node_options(app, common);
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "estimator");
  const ntvarm::ConfigOptions flags(app, c);
  CLI11_PARSE(app, argc, argv);

  try {
    if (!file.path.empty())
      ntvarm::read_yaml(ntvarm::load_yaml_file(file.path), ntvarm::YamlFields(file.path), "", c);
    flags.apply(c);
    c.log = ntvarm::restart_output_path(c.log, file.restart);
    c.summary = ntvarm::restart_output_path(c.summary, file.restart);
    if (app.count("--name")) c.name = common.name;
    ntvarm::setup_node_logging(c.name, common.log_level);
    e::NodeOptions o = estimator_options(c);
    o.restarted = file.restart > 0;
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.topic_remap = common.topic_remap();
    o.participant = common.participant(c.name);
    const e::NodeSummary summary = e::run_estimator_node(o);
    const std::string text = summary.to_json();
    std::printf("%s\n", text.c_str());
    if (!c.summary.empty()) ntvarm::write_summary_file(c.summary, text);
    return 0;
  } catch (const std::exception& ex) {
    spdlog::error("{}", ex.what());
    return 2;
  }
}
