// The live view's configuration, declared once (ntvarm/config/field.hpp): VizSettings is the `viz:` section
// of a scenario; VizNodeConfig adds what the launcher fills in (the robot, the hosted controllers, the run's
// controller.yaml, the summary) and is the file `viz_node --config FILE` reads. Each field is also a flag of
// viz_node; `ntv describe node viz` lists them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"

namespace ntvarm::viz {

struct VizSettings {
  std::uint64_t port = 8765;
  std::string bind = "127.0.0.1";
  double tf_rate = 50.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(port).doc("TCP port of the server (0: any free one)").max(65535));
    a->Visit(NTVARM_FIELD(bind).doc("address to listen on"));
    a->Visit(NTVARM_FIELD(tf_rate)
                 .doc("derived messages (frames, tracking error) per second and channel, at most")
                 .unit("1/s")
                 .min(0.1)
                 .max(1000.0));
  }
};

struct VizNodeConfig {
  VizSettings settings;
  std::string robot = "thesis2link";
  std::vector<std::string> controllers;
  std::string controller_config;
  std::string topics;
  std::string state_topic = "ntvarm/joint_state";
  std::string reference_topic = "ntvarm/reference";
  std::uint64_t client_queue_bytes = 1u << 20;
  std::uint64_t max_message_bytes = 64u * 1024;
  std::string web_dir;
  double duration = 0.0;
  std::string summary;

  template <class Archive>
  void Serialize(Archive* a) {
    settings.Serialize(a);
    a->Visit(NTVARM_FIELD(robot).doc("built-in robot name or URDF path, for the frames and the 3D model"));
    a->Visit(NTVARM_FIELD(controllers).doc("the hosted controllers (the page's buttons; empty: unknown)"));
    a->Visit(
        NTVARM_FIELD(controller_config)
            .doc("controller.yaml of the run: q_d from its trajectory (ghost arm, tracking error); empty: "
                 "q_d only from Reference samples"));
    a->Visit(NTVARM_FIELD(topics).doc("only topics matching this regex (empty: every topic)"));
    a->Visit(NTVARM_FIELD(state_topic).doc("JointState topic the frames follow"));
    a->Visit(NTVARM_FIELD(reference_topic).doc("Reference topic of the ghost arm"));
    a->Visit(NTVARM_FIELD(client_queue_bytes)
                 .doc("per client: queued bytes past which data is dropped")
                 .unit("bytes")
                 .min(1));
    a->Visit(NTVARM_FIELD(max_message_bytes).doc("largest client message accepted").unit("bytes").min(1));
    a->Visit(NTVARM_FIELD(web_dir).doc("folder of the live page's files (empty: the built-in one)"));
    a->Visit(
        NTVARM_FIELD(duration).doc("wall time to run (0: until SIGINT/SIGTERM)").unit("s").non_negative());
    a->Visit(NTVARM_FIELD(summary).doc("write the summary JSON here too (empty: printed only)"));
  }
};

}  // namespace ntvarm::viz
