// The top level of a scenario file, declared once (ntvarm/config/field.hpp): `ntv describe scenario` and
// docs/scenarios.md list it. The node sections are declared by their nodes (`ntv describe node NAME`); the
// sections that are lists or variants are parsed by parse_scenario itself.
#pragma once

#include <cstdint>
#include <string>

#include "ntvarm/config/field.hpp"

namespace ntvarm::launch {

struct ScenarioSettings {
  std::string name;
  std::string description;
  double dt = 0.002;
  double duration = 10.0;
  std::string mode = "lockstep";
  std::uint64_t seed = 1;
  std::int64_t domain = -1;
  bool loopback = true;
  std::uint64_t background_nice = 0;
  double transient = 0.0;
  std::string security;
  std::string initial_controller_state;

  template <class Archive>
  void Serialize(Archive* a) {
    config::External robot{"name, URDF path or {file, lock, chain}", "required"};
    config::External scheduling{"mapping {priority, placement}", "none"};
    config::External plant{"mapping (plant settings)", "{}"};
    config::External controller{"mapping", "required"};
    config::External estimator{"mapping", "none: no estimator"};
    config::External recorder{"mapping", "none: not recorded"};
    config::External wire{"mapping (wire_node's configuration)", "none: no wire"};
    config::External viz{"mapping (viz_node's settings)", "none: no live view"};
    config::External supervise{"mapping {restart, max_restarts, tolerate}", "none"};
    config::External faults{"list of {kill, at, signal, down}", "[]"};
    a->Visit(NTVARM_FIELD(name).doc("run folder stem; empty: the file's stem (letters, digits, _ - .)"));
    a->Visit(NTVARM_FIELD(description).doc("free text, copied to the summary"));
    a->Visit(config::field("robot", &robot)
                 .doc("built-in robot name, URDF path (relative to the scenario file) or {file, lock, chain} "
                      "(docs/robots.md)")
                 .required());
    a->Visit(NTVARM_FIELD(dt).doc("plant step").unit("s").positive());
    a->Visit(NTVARM_FIELD(duration).doc("simulated time").unit("s").positive());
    a->Visit(NTVARM_FIELD(mode)
                 .doc("lockstep (deterministic) or realtime (wall clock)")
                 .choices({"lockstep", "realtime"}));
    a->Visit(
        config::field("scheduling", &scheduling)
            .doc("realtime only: SCHED_FIFO priority and placement of the node set (launch/placement.hpp)"));
    a->Visit(NTVARM_FIELD(seed).doc("noise and wire seeds derive from it"));
    a->Visit(NTVARM_FIELD(domain).doc("DDS domain id; -1: chosen by the launcher").min(-1).max(232));
    a->Visit(
        NTVARM_FIELD(loopback).doc("loopback-only DDS (false: Cyclone's defaults, for runs across hosts)"));
    a->Visit(NTVARM_FIELD(background_nice)
                 .doc("nice levels the nodes outside the loop (estimator, recorder, viewer) start below the "
                      "launcher and the loop's nodes: faster on a machine with CPU to spare, much slower "
                      "beside other CPU-bound work (docs/results/perf-loop-2026-12-22.md)")
                 .max(19));
    a->Visit(NTVARM_FIELD(transient)
                 .doc("the metrics skip t < transient; must be < duration")
                 .unit("s")
                 .non_negative());
    a->Visit(NTVARM_FIELD(security).doc(
        "DDS Security folder (`ntv security init DIR`), relative to the scenario file"));
    a->Visit(NTVARM_FIELD(initial_controller_state)
                 .doc("start the active controller from a saved adaptive state (an earlier run's "
                      "controller_state.txt)"));
    a->Visit(config::field("plant", &plant).doc("the plant's settings (`ntv describe node plant`)"));
    a->Visit(config::field("controller", &controller)
                 .doc("the controller node's configuration (`ntv describe node controller`)")
                 .required());
    a->Visit(
        config::field("estimator", &estimator).doc("runs estimator_node (`ntv describe node estimator`)"));
    a->Visit(config::field("recorder", &recorder)
                 .doc("records the run to recording.mcap (`ntv describe node recorder`)"));
    a->Visit(config::field("wire", &wire)
                 .doc("wire_node between the plant and the nodes behind it (`ntv describe node wire`)"));
    a->Visit(
        config::field("viz", &viz)
            .doc("viz_node: the live view over the Foxglove WebSocket protocol (`ntv describe node viz`)"));
    a->Visit(config::field("supervise", &supervise)
                 .doc("the launcher restarts these nodes when they die, or goes on without them"));
    a->Visit(config::field("faults", &faults).doc("for fault tests: signal a node at a simulated time"));
  }
};

}  // namespace ntvarm::launch
