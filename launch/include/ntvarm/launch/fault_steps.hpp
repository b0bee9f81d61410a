// Where a lockstep run's faults act: the launcher gives the plant a pause before each of these steps (its
// configuration's `pauses`), waits for the plant's status saying it is paused there, signals the nodes,
// restarts the supervised ones that are due, waits for what that needs, and resumes the plant. So a fault
// lands at exactly its step however fast the loop runs (docs/faults.md).
#pragma once

#include <cstdint>
#include <vector>

#include "ntvarm/launch/scenario.hpp"
#include "ntvarm/plant/step_pause.hpp"

namespace ntvarm::launch {

/// The first step whose time k dt is at or after `t` (a time within 1e-9 steps of a step is that step),
/// at most steps - 1.
std::uint64_t fault_step(double t, double dt, std::uint64_t steps);

/// Whether the scenario restarts `node` when it dies (supervise.restart).
bool restarted(const Scenario& s, const std::string& node);

/// The step at which a killed supervised node is started again: fault_step(at + down).
std::uint64_t restart_step(const Scenario& s, const FaultSpec& f);

/// The plant's pauses for the scenario's faults (lockstep), in step order: one before each fault's step,
/// naming the node stopped there, and one before each restart's, naming the node that rejoins there.
std::vector<plant::StepPause> lockstep_pauses(const Scenario& s);

}  // namespace ntvarm::launch
