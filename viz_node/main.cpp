// viz_node: watch and steer a running domain from Foxglove or a browser. See ntvarm/viz/viz_node.hpp and
// docs/live-view.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/viz/viz_node.hpp"

#ifndef NTVARM_VIZ_WEB_DIR
#define NTVARM_VIZ_WEB_DIR ""
#endif

int main(int argc, char** argv) {
  CLI::App app{
      "viz_node: serves a running domain over the Foxglove WebSocket protocol (ws://HOST:PORT, subprotocol "
      "foxglove.websocket.v1) and the built-in live page (http://HOST:PORT/)"};
  ntvarm::viz::VizOptions o;
  o.web_dir = NTVARM_VIZ_WEB_DIR;
  int domain = -1;
  bool no_loopback = false;
  std::string name = "viz", security_dir, summary_path;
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
  app.add_option("--port", o.port, "TCP port of the server (0: any free one)")->capture_default_str();
  app.add_option("--bind", o.bind_address, "address to listen on")->capture_default_str();
  app.add_option("--topics", o.topics_regex, "only topics matching this regex (default: every topic)");
  app.add_option("--robot", o.robot, "robot (built-in name or URDF path) for the frames and the 3D model")
      ->capture_default_str();
  app.add_option("--controllers", o.controllers, "hosted controllers, comma-separated (the page's buttons)")
      ->delimiter(',');
  app.add_option("--controller-config", o.controller_config,
                 "controller.yaml of the run: q_d from its trajectory (ghost arm, tracking error)");
  app.add_option("--state-topic", o.state_topic, "JointState topic the frames follow")->capture_default_str();
  app.add_option("--reference-topic", o.reference_topic, "Reference topic of the ghost arm")
      ->capture_default_str();
  app.add_option("--tf-rate", o.tf_rate_hz,
                 "derived messages (frames, tracking error) per second and channel, at most")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--client-queue-bytes", o.max_queued_bytes,
                 "per client: queued bytes past which data is dropped")
      ->capture_default_str();
  app.add_option("--max-message-bytes", o.max_message_bytes, "largest client message accepted")
      ->capture_default_str();
  app.add_option("--web-dir", o.web_dir, "folder of the live page's files")->capture_default_str();
  app.add_option("--duration", o.duration_s, "wall seconds to run (0: until SIGINT/SIGTERM)")
      ->capture_default_str();
  app.add_option("--summary", summary_path, "write the summary JSON here too");
  CLI11_PARSE(app, argc, argv);
  try {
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
    if (!summary_path.empty()) ntvarm::write_summary_file(summary_path, summary);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viz_node: %s\n", e.what());
    return 1;
  }
}
