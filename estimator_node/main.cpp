// estimator_node: the self-tuning estimator of one robot on the DDS bus. See
// ntvarm/estimator/estimator_node.hpp.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "ntvarm/estimator/estimator_config.hpp"
#include "ntvarm/estimator/estimator_node.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_archives.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/node/writer_names.hpp"

namespace {

// --config FILE: the node's declared configuration (ntvarm/estimator/estimator_config.hpp, written by the
// launcher); an option given on the command line as well overrides the file.
void apply_config_file(const std::string& path, const CLI::App& app, ntvarm::estimator::NodeOptions& o,
                       std::string& robot, std::string& forgetting, bool& planar, bool& no_planar,
                       std::string& summary_path) {
  ntvarm::estimator::EstimatorNodeConfig c;
  ntvarm::read_yaml(ntvarm::load_yaml_file(path), ntvarm::YamlFields(path), "", c);
  const auto given = [&](const char* option) { return app.count(option) > 0; };
  const ntvarm::estimator::EstimatorSettings& s = c.settings;
  if (!given("--robot")) robot = c.robot;
  if (!given("--name")) o.node_name = c.name;
  if (!given("--source")) o.source = c.source;
  if (!given("--dt")) o.dt = c.dt;
  if (!given("--duration")) o.duration = c.duration;
  if (!given("--best-effort")) o.best_effort_inputs = c.best_effort;
  if (!given("--log")) o.log_path = c.log;
  if (!given("--summary")) summary_path = c.summary;
  if (!given("--every")) o.every = s.every;
  if (!given("--estimator")) o.method = s.method;
  if (!given("--lambda")) o.lambda = s.lambda;
  if (!given("--forgetting")) forgetting = s.forgetting;
  if (!given("--excitation-threshold")) o.excitation_threshold = s.excitation_threshold;
  if (!given("--gain")) o.gradient_gain = s.gain;
  if (!given("--sigma")) o.sigma = s.sigma;
  if (!given("--warmup")) o.warmup_samples = s.warmup;
  if (!given("--unknown-links")) o.unknown_links.assign(s.unknown_links.begin(), s.unknown_links.end());
  if (!given("--planar") && !given("--no-planar")) {
    planar = s.planar == "true";
    no_planar = s.planar == "false";
  }
  if (!given("--projection")) o.projection = s.projection;
  if (!given("--initial-from-model")) o.initial_from_model = s.initial_from_model;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"estimator_node: estimates the inertial parameters of a robot's unknown links on the DDS bus"};
  ntvarm::estimator::NodeOptions o;
  std::string robot = "thesis2link", forgetting = "directional";
  bool planar = false, no_planar = false;
  ntvarm::CommonNodeOptions common;
  common.name = o.node_name;
  common.name_help = "node name, also the estimates' estimator field";
  ntvarm::add_robot_options(app, robot, o.robot_id);
  ntvarm::add_common_node_options(app, common);
  app.add_option("--source", o.source, "the command source whose torques the plant applies")
      ->capture_default_str();
  app.add_option("--dt", o.dt, "plant step [s]")->capture_default_str();
  app.add_option("--sigma", o.sigma, "filter pole [1/s]")->capture_default_str();
  app.add_option("--estimator", o.method, "rls, qr or gradient")->capture_default_str();
  app.add_option("--lambda", o.lambda, "forgetting factor per step (applied as lambda^every per update)")
      ->capture_default_str();
  app.add_option("--forgetting", forgetting, "rls: directional or exponential")->capture_default_str();
  app.add_option("--excitation-threshold", o.excitation_threshold,
                 "rls directional: eigenvalue of the recent excitation that counts as excited")
      ->capture_default_str();
  app.add_option("--gain", o.gradient_gain, "gradient: adaptation gain")->capture_default_str();
  app.add_option("--unknown-links", o.unknown_links, "0-based links to estimate (default: the last)")
      ->delimiter(',');
  app.add_flag("--planar", planar, "estimate [Izz, m, mcx, mcy] per link (default for thesis2link)");
  app.add_flag("--no-planar", no_planar, "estimate all 10 parameters per link");
  app.add_flag("--projection", o.projection, "project onto physically consistent parameters");
  app.add_flag("--initial-from-model", o.initial_from_model, "start at the model's values instead of 0");
  app.add_option("--every", o.every, "steps between estimates")->capture_default_str();
  app.add_option("--warmup", o.warmup_samples, "samples that only fill the filters")->capture_default_str();
  app.add_option("--duration", o.duration, "stop after the step at this simulated time [s] (0: no limit)")
      ->capture_default_str();
  app.add_flag("--best-effort", o.best_effort_inputs,
               "read states and commands best-effort (a killed estimator cannot stall the plant)");
  app.add_option("--log", o.log_path, "write a CSV of every published estimate here");
  std::string summary_path;
  app.add_option("--summary", summary_path, "write the summary JSON (also printed at the end) here");
  std::string state_writers, command_writers, estimate_readers;
  app.add_option("--estimate-readers", estimate_readers,
                 "before the first estimate, wait for the estimate readers of these nodes (default: none)");
  app.add_option("--state-writers", state_writers,
                 "take states only from these nodes (NAME,NAME; default: any)");
  app.add_option("--command-writers", command_writers, "take commands only from these nodes (default: any)");
  app.add_option("--max-step-gap", o.max_step_gap, "drop a state or command whose step jumps further")
      ->capture_default_str();
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "estimator");
  CLI11_PARSE(app, argc, argv);

  try {
    o.node_name = common.name;
    if (!file.path.empty())
      apply_config_file(file.path, app, o, robot, forgetting, planar, no_planar, summary_path);
    common.name = o.node_name;
    o.log_path = ntvarm::restart_output_path(o.log_path, file.restart);
    summary_path = ntvarm::restart_output_path(summary_path, file.restart);
    ntvarm::setup_node_logging(o.node_name, common.log_level);
    if (planar && no_planar) throw std::invalid_argument("--planar and --no-planar exclude each other");
    if (forgetting != "directional" && forgetting != "exponential")
      throw std::invalid_argument("--forgetting must be directional or exponential");
    o.directional = forgetting == "directional";
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.topic_remap = common.topic_remap();
    o.participant = common.participant();
    o.state_writers = ntvarm::node::split_names(state_writers);
    o.command_writers = ntvarm::node::split_names(command_writers);
    o.estimate_readers = ntvarm::node::split_names(estimate_readers);
    o.model = ntvarm::load_robot(robot);
    o.planar = planar || (!no_planar && robot == "thesis2link");
    const ntvarm::estimator::NodeSummary summary = ntvarm::estimator::run_estimator_node(o);
    const std::string text = summary.to_json();
    std::printf("%s\n", text.c_str());
    if (!summary_path.empty()) ntvarm::write_summary_file(summary_path, text);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
