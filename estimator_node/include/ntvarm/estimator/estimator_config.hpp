// The estimator node's configuration, declared once (ntvarm/config/field.hpp): EstimatorSettings is the
// `estimator:` section of a scenario; EstimatorNodeConfig adds what the launcher fills in (robot, step,
// duration, output paths) and is the file `estimator_node --config FILE` reads. `ntv describe node
// estimator` lists the fields.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"

namespace ntvarm::estimator {

struct EstimatorSettings {
  std::uint64_t every = 10;
  std::string method = "rls";
  double lambda = 0.999;
  std::string forgetting = "directional";
  double excitation_threshold = 100.0;
  double gain = 1.0;
  double sigma = 10.0;
  std::uint64_t warmup = 0;
  std::vector<std::size_t> unknown_links;
  std::string planar = "auto";
  bool projection = false;
  bool initial_from_model = false;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(every).doc("steps between estimates").unit("steps").min(1));
    a->Visit(NTVARM_FIELD(method).doc("the estimator (7.56-7.66)").choices({"rls", "qr", "gradient"}));
    a->Visit(NTVARM_FIELD(lambda)
                 .doc("forgetting factor per step (applied as lambda^every per update)")
                 .positive()
                 .max(1.0));
    a->Visit(NTVARM_FIELD(forgetting)
                 .doc("rls: directional (no wind-up without excitation) or exponential")
                 .choices({"directional", "exponential"}));
    a->Visit(NTVARM_FIELD(excitation_threshold)
                 .doc("rls directional: eigenvalue of the recent excitation that counts as excited")
                 .non_negative());
    a->Visit(NTVARM_FIELD(gain).doc("gradient: adaptation gain Gamma").positive());
    a->Visit(NTVARM_FIELD(sigma).doc("pole of the regressor filters").unit("1/s").positive());
    a->Visit(NTVARM_FIELD(warmup).doc("samples that only fill the filters").unit("samples"));
    a->Visit(NTVARM_FIELD(unknown_links).doc("0-based links to estimate; empty: the last"));
    a->Visit(NTVARM_FIELD(planar)
                 .doc("estimate [Izz, m, mcx, mcy] per link; auto: for thesis2link")
                 .choices({"auto", "true", "false"}));
    a->Visit(NTVARM_FIELD(projection).doc("project onto physically consistent parameters after each update"));
    a->Visit(NTVARM_FIELD(initial_from_model).doc("start at the model's values instead of 0"));
  }
};

struct EstimatorNodeConfig {
  EstimatorSettings settings;
  std::string robot = "thesis2link";
  std::uint32_t robot_id = 0;
  std::string name = "estimator";
  std::string source = "controller";
  double dt = 1e-3;
  double duration = 0.0;
  bool best_effort = false;
  std::vector<std::string> state_writers, command_writers, estimate_readers;
  std::uint64_t max_step_gap = 100000;
  std::vector<std::string> observers;
  std::string log;
  std::string summary;

  template <class Archive>
  void Serialize(Archive* a) {
    settings.Serialize(a);
    a->Visit(NTVARM_FIELD(robot).doc("built-in robot name or URDF path"));
    a->Visit(NTVARM_FIELD(robot_id).doc("robot id (the DDS key of its samples)"));
    a->Visit(NTVARM_FIELD(name).doc("node name, also the estimates' estimator field (1..31 characters)"));
    a->Visit(NTVARM_FIELD(source).doc("the command source whose torques the plant applies"));
    a->Visit(NTVARM_FIELD(dt).doc("plant step").unit("s").positive());
    a->Visit(NTVARM_FIELD(duration)
                 .doc("stop after the step at this simulated time (0: no limit)")
                 .unit("s")
                 .non_negative());
    a->Visit(NTVARM_FIELD(best_effort)
                 .doc("read states and commands best-effort (a killed estimator cannot stall the plant)"));
    a->Visit(NTVARM_FIELD(state_writers).doc("take states only from these nodes (by name; empty: any)"));
    a->Visit(NTVARM_FIELD(command_writers).doc("take commands only from these nodes (by name; empty: any)"));
    a->Visit(NTVARM_FIELD(estimate_readers)
                 .doc("before the first estimate, wait for the estimate readers of these nodes (by name)"));
    a->Visit(NTVARM_FIELD(max_step_gap)
                 .doc("drop a state or command whose step lies further beyond the last pair's")
                 .unit("steps")
                 .min(1));
    a->Visit(NTVARM_FIELD(observers).doc(
        "nodes (NAME or NAME@TOPIC_REGEX) that must get whole what this node writes: READY "
        "waits for their readers on each writer (launcher: the recorder)"));
    a->Visit(NTVARM_FIELD(log).doc("CSV of every published estimate (empty: none)"));
    a->Visit(NTVARM_FIELD(summary).doc("summary JSON (empty: printed only)"));
  }
};

}  // namespace ntvarm::estimator
