// The checks of a parsed scenario that need more than one key, or the robot, or a file: everything a node
// would refuse, or run wrongly, once started is refused here first, as ScenarioError "file:line: key: what".
#pragma once

#include <yaml-cpp/yaml.h>

#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {

// Bounds of a runnable scenario (docs/security-and-faults.md says why each is where it is).
struct ScenarioBounds {
  double max_dt = 0.1;                    // s: a plant step of the arm's dynamics, 10 Hz at least
  double min_realtime_dt = 2e-4;          // s: below the loop's round trip on this machine kind (~0.25 ms)
  double max_position = 1e3;              // rad (or m): initial state and reference
  double max_velocity = 1e4;              // rad/s
  double max_acceleration = 1e7;          // rad/s^2, of the reference
  std::size_t reference_samples = 20000;  // reference points checked, spread over the run
};

/// Throws ScenarioError naming the key and its line in `root` (the scenario as parsed).
void check_scenario(const Scenario& s, const YAML::Node& root, const YamlFields& fields,
                    const ScenarioBounds& bounds = {});

}  // namespace ntvarm::launch
