// viz_node: watch and steer a running domain from Foxglove or a browser. See ntvarm/viz/viz_node.hpp and
// docs/live-view.md; its configuration: ntvarm/viz/viz_config.hpp (`--config FILE`, or the flags generated
// from it).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/viz/viz_config.hpp"
#include "ntvarm/viz/viz_node.hpp"

#ifndef NTVARM_VIZ_WEB_DIR
#define NTVARM_VIZ_WEB_DIR ""
#endif

int main(int argc, char** argv) {
  CLI::App app{
      "viz_node: serves a running domain over the Foxglove WebSocket protocol (ws://HOST:PORT, subprotocol "
      "foxglove.websocket.v1) and the built-in live page (http://HOST:PORT/)"};
  int domain = -1;
  bool no_loopback = false;
  std::string name = "viz", security_dir;
  app.add_option("--domain", domain, "DDS domain id (default: NTVARM_DOMAIN_ID or 0)");
  app.add_flag("--no-loopback", no_loopback, "use Cyclone's default network configuration");
  app.add_option("--name", name, "node name announced in discovery")->capture_default_str();
  app.add_option("--security", security_dir, "DDS Security folder (ntv security init)");
  std::string run_id;
  const CLI::Option* run_id_option =
      app.add_option(
             "--run-id", run_id,
             "the run whose loop to watch (its DDS partition, printed by ntv launch; '': nodes started "
             "without one); default: the run whose nodes are on the domain")
          ->check(CLI::Validator(ntvarm::check_run_id, "RUN_ID"));
  ntvarm::viz::VizNodeConfig c;
  c.web_dir = NTVARM_VIZ_WEB_DIR;
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "viz");
  const ntvarm::ConfigOptions flags(app, c);
  CLI11_PARSE(app, argc, argv);
  try {
    if (!file.path.empty())
      ntvarm::read_yaml(ntvarm::load_yaml_file(file.path), ntvarm::YamlFields(file.path), "", c);
    flags.apply(c);
    ntvarm::viz::VizOptions o;
    o.port = static_cast<std::uint16_t>(c.settings.port);
    o.bind_address = c.settings.bind;
    o.tf_rate_hz = c.settings.tf_rate;
    o.robot = c.robot;
    o.controllers = c.controllers;
    o.controller_config = c.controller_config;
    o.topics_regex = c.topics;
    o.state_topic = c.state_topic;
    o.reference_topic = c.reference_topic;
    o.max_queued_bytes = static_cast<std::size_t>(c.client_queue_bytes);
    o.max_message_bytes = static_cast<std::size_t>(c.max_message_bytes);
    o.web_dir = c.web_dir.empty() ? NTVARM_VIZ_WEB_DIR : c.web_dir;
    o.duration_s = c.duration;
    o.domain_id = domain >= 0 ? static_cast<std::uint32_t>(domain) : ntvarm::domain_from_environment(0);
    o.loopback = !no_loopback;
    o.participant = ntvarm::transport::node_settings(name, security_dir);
    o.participant.run_id = run_id;
    o.find_run = run_id_option->count() == 0;
    o.log = [](const std::string& line) { std::fprintf(stderr, "viz_node: %s\n", line.c_str()); };
    o.on_ready = [&o](std::uint16_t port) {
      std::printf("viz_node: serving ws://%s:%u (Foxglove) and http://%s:%u/ (live page)\n",
                  o.bind_address.c_str(), port, o.bind_address.c_str(), port);
      std::fflush(stdout);
    };
    ntvarm::StopFlag& stop = ntvarm::StopFlag::process();
    const std::string summary = ntvarm::viz::run_viz_node(o, [&stop] { return stop.requested(); });
    std::printf("%s\n", summary.c_str());
    if (!c.summary.empty()) ntvarm::write_summary_file(c.summary, summary);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viz_node: %s\n", e.what());
    return 1;
  }
}
