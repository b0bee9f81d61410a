// The plant node's configuration, declared once (ntvarm/config/field.hpp): `plant_node --config FILE` reads
// it, its command-line flags are generated from it (ntvarm/node/config_options.hpp), `ntv describe node
// plant` and docs/scenarios.md list it. A scenario's `plant:` section is PlantSettings; the launcher fills in
// the rest and writes <run>/plant.yaml, for example:
//
//   robot: thesis2link
//   mode: lockstep
//   dt: 0.001
//   duration: 5
//   q0: [0.1, -0.2]
//   torque_limit: 200
//   noise: {type: uniform, q: 0.001, qd: 0.01}
//   payload_changes: [{time: 2, link: 1, mass: 10}]
//   disturbances: [{start: 1, stop: 1.5, amplitude: [5, 0]}]
//   log: plant.csv
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/plant/plant_events.hpp"
#include "ntvarm/plant/step_pause.hpp"

namespace ntvarm::plant {

/// Measurement noise on the published state (the truth is published beside it).
struct NoiseSettings {
  std::string type = "none";
  double q = 0.0;
  double qd = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(type).doc("distribution").choices({"none", "uniform", "gaussian"}));
    a->Visit(NTVARM_FIELD(q)
                 .doc("position noise: half-width (uniform) or std (gaussian)")
                 .unit("rad")
                 .non_negative());
    a->Visit(NTVARM_FIELD(qd).doc("velocity noise, the same way").unit("rad/s").non_negative());
  }
};

/// What a scenario's `plant:` section gives.
struct PlantSettings {
  Eigen::VectorXd q0, qd0;
  Eigen::VectorXd torque_limit;
  std::uint64_t hold_after = 20;
  std::string hold_mode = "gravity";
  double hold_damping = 5.0;
  NoiseSettings noise;
  std::vector<PayloadChange> payload_changes;
  std::vector<Disturbance> disturbances;

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(
        NTVARM_FIELD(q0).doc("initial joint positions; empty: zeros").unit("rad").shape(Shape::per_joint));
    a->Visit(NTVARM_FIELD(qd0)
                 .doc("initial joint velocities; empty: zeros")
                 .unit("rad/s")
                 .shape(Shape::per_joint));
    a->Visit(NTVARM_FIELD(torque_limit)
                 .doc("joint torque limit; empty: the model's effort limits")
                 .unit("N m")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(hold_after).doc("periods without a valid command before the safe hold").min(1));
    a->Visit(NTVARM_FIELD(hold_mode)
                 .doc("safe hold: gravity (gravity compensation and damping) or zero torque")
                 .choices({"gravity", "zero"}));
    a->Visit(NTVARM_FIELD(hold_damping).doc("safe hold damping").unit("N m s/rad").non_negative());
    a->Visit(NTVARM_FIELD(noise).doc("measurement noise on the published state"));
    config::External changes{"list of {" + config::field_names_of(PayloadChange{}) + "}", "[]"};
    config::External forces{"list of {" + config::field_names_of(Disturbance{}) + "}", "[]"};
    a->Visit(config::field("payload_changes", &changes).doc("link mass changes at given times"));
    a->Visit(config::field("disturbances", &forces)
                 .doc("external joint torques amplitude * (frequency > 0 ? sin(2 pi f (t - start)) : 1) for "
                      "start <= t < stop"));
  }
};

struct PlantNodeConfig {
  PlantSettings settings;
  std::string robot = "thesis2link";
  std::uint32_t robot_id = 0;
  std::string name = "plant";
  std::string mode = "lockstep";
  double dt = 1e-3;
  double duration = 10.0;
  std::uint64_t seed = 1;
  std::string source;
  std::vector<std::string> command_relays{"wire"};
  double lockstep_timeout = 0.2;
  double lockstep_wait_limit = 90.0;
  double start_timeout = 30.0;
  std::vector<std::string> peers, state_readers, command_writers;
  std::vector<std::string> observers;
  std::uint64_t status_every = 100;
  std::uint64_t realtime_priority = 70;
  std::uint64_t state_write_priority = 0;
  std::int64_t realtime_cpu = -1;
  bool lock_memory = true;
  std::string log;
  std::string summary;
  std::vector<StepPause> pauses;

  template <class Archive>
  void Serialize(Archive* a) {
    settings.Serialize(a);
    a->Visit(NTVARM_FIELD(robot).doc("built-in robot name or URDF path"));
    a->Visit(NTVARM_FIELD(robot_id).doc("robot id (the DDS key of its samples)"));
    a->Visit(NTVARM_FIELD(name).doc("node name (logs, status, discovery)"));
    a->Visit(NTVARM_FIELD(mode)
                 .doc("lockstep (steps once it holds the step's command) or realtime (wall clock)")
                 .choices({"lockstep", "realtime"}));
    a->Visit(NTVARM_FIELD(dt).doc("step").unit("s").positive());
    a->Visit(NTVARM_FIELD(duration).doc("simulated time").unit("s").non_negative());
    a->Visit(NTVARM_FIELD(seed).doc("measurement noise seed"));
    a->Visit(NTVARM_FIELD(source).doc("accept commands only from this source (empty: any)"));
    a->Visit(NTVARM_FIELD(command_relays).doc("node names that may relay the selected source's commands"));
    a->Visit(NTVARM_FIELD(lockstep_timeout)
                 .doc("wall time to wait for one command before asking whether its source still lives")
                 .unit("s")
                 .positive());
    a->Visit(NTVARM_FIELD(lockstep_wait_limit)
                 .doc("lockstep: fail the run when a step's command has not come after this long although "
                      "its source lives (announced, not FAILED)")
                 .unit("s")
                 .positive());
    a->Visit(NTVARM_FIELD(start_timeout).doc("wall time to wait for the peers").unit("s").non_negative());
    a->Visit(
        NTVARM_FIELD(peers).doc("required: before step 0, wait for these nodes' NodeStatus READY (by name)"));
    a->Visit(NTVARM_FIELD(state_readers)
                 .doc("required: before step 0, wait until the state writer matched these nodes' readers (by "
                      "name)"));
    a->Visit(NTVARM_FIELD(command_writers)
                 .doc("required: before step 0, wait until the command reader matched these nodes' writers "
                      "(by name)"));
    a->Visit(NTVARM_FIELD(observers).doc(
        "nodes (NAME or NAME@TOPIC_REGEX) that must get whole what the plant writes: READY "
        "waits for their readers on each writer, then fails naming who is missing (launcher: "
        "the recorder)"));
    a->Visit(NTVARM_FIELD(status_every).doc("steps between status samples").unit("steps").min(1));
    a->Visit(
        NTVARM_FIELD(realtime_priority)
            .doc("realtime: SCHED_FIFO priority of the node's threads (0: time-shared); skipped if refused")
            .max(99));
    a->Visit(NTVARM_FIELD(state_write_priority)
                 .doc("realtime: SCHED_FIFO priority to write the state at (0: the node's)")
                 .max(99));
    a->Visit(
        NTVARM_FIELD(realtime_cpu).doc("realtime: bind the node's threads to this CPU (-1: any)").min(-1));
    a->Visit(NTVARM_FIELD(lock_memory).doc("realtime: lock the node's memory (mlockall)"));
    a->Visit(NTVARM_FIELD(log).doc("CSV of every step (empty: none)"));
    a->Visit(NTVARM_FIELD(summary).doc("summary JSON (empty: printed only)"));
    config::External steps{"list of {" + config::field_names_of(StepPause{}) + "}", "[]"};
    a->Visit(
        config::field("pauses", &steps)
            .doc("lockstep: pauses before given steps (the launcher's fault steps; realtime refuses them)"));
  }
};

/// Reads a `plant:` section (`where` "plant") or the settings part of a plant file (`where` ""), its lists
/// included; `dof` checks joint-sized values and links (0: not checked). Throws YamlError.
PlantSettings read_plant_settings(const YAML::Node& map, const YamlFields& fields, const std::string& where,
                                  std::size_t dof);
/// Reads a whole plant file (the settings and the node's fields).
PlantNodeConfig read_plant_config(const YAML::Node& map, const YamlFields& fields, std::size_t dof = 0);
/// The file, lists included.
YAML::Node write_plant_config(const PlantNodeConfig& config);

}  // namespace ntvarm::plant
