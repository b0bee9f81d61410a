// viz_node: a live view of a running domain. An observer on the bus (bus_observer.hpp) serves every topic
// over the Foxglove WebSocket protocol (raw CDR, the omgidl schema of ntvarm.idl), adds derived channels
// (the arm's frames from forward kinematics of the measured q and of q_d, the robot description), takes
// ControllerSelect / WireControl from clients (control_requests.hpp), and answers plain HTTP GETs with the
// built-in live page (viz_node/web). Two threads: DDS (discovery and takes) and the server (every client
// and the Bridge); the DDS thread hands samples over through a bounded queue, so a busy
// server drops samples (counted) rather than delay the takes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ntvarm/transport/participant.hpp"

namespace ntvarm::viz {

struct VizOptions {
  std::uint32_t domain_id = 0;
  bool loopback = true;
  transport::ParticipantSettings participant;  // its run_id: the run to watch, unless find_run
  // Watch the run whose nodes announce themselves on the domain (run_finder.hpp) instead of
  // participant.run_id; the server serves meanwhile.
  bool find_run = false;
  std::string topics_regex;  // empty: every topic
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port
  std::string robot = "thesis2link";
  std::vector<std::string> controllers;  // hosted controllers (the live page's buttons); empty: unknown
  std::string web_dir;                   // the live page's files
  std::string state_topic = "ntvarm/joint_state";
  std::string reference_topic = "ntvarm/reference";
  // The controller's configuration (controller.yaml): q_d of each state from its trajectory, for the ghost
  // arm and the tracking error. Empty: q_d only from Reference samples on reference_topic.
  std::string controller_config;
  double tf_rate_hz = 50.0;  // derived messages (frames, tracking error) per second and channel, at most
  std::size_t max_queued_bytes = 1u << 20;
  std::size_t max_message_bytes = 64u * 1024;
  std::size_t max_pending_samples = 4096;  // DDS thread -> server thread
  double duration_s = 0.0;                 // 0: until stopped
  std::function<void(const std::string&)> log;
  std::function<void(std::uint16_t port)> on_ready;  // the server listens (port: the one bound)
};

// Runs until `stop_requested()` or the duration; returns the summary JSON (counters). Throws on set-up
// failure.
std::string run_viz_node(const VizOptions& options, const std::function<bool()>& stop_requested);

}  // namespace ntvarm::viz
