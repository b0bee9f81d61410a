// Where the nodes of a realtime run execute: each node's SCHED_FIFO priority and CPU. Shared by the
// launcher (a scenario's `scheduling:` section) and bench_loop --full, so that a launched run is placed as
// the benchmark measured it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/launch/node_set.hpp"
#include "ntvarm/plant/plant_config.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::launch {

// One node: its SCHED_FIFO priority (0: time-shared), the CPU it binds itself to (its file's realtime_cpu;
// -1: none), and the CPUs it starts on (it inherits them; empty: any).
struct Placement {
  int priority = 0;
  int own_cpu = -1;
  std::vector<int> start_cpus;
  int state_write_priority = 0;  // the plant's, for its state writes (0: its priority)
};

/// The placements of the five roles. `priority` is the loop's lowest (the controller's): the plant runs at
/// priority + 2, the wire at + 1, the plant's state writes at priority - 1; 0 runs the loop time-shared.
/// `cpus` are the CPUs the run may use (the loop takes the last one). Plans:
///   one_cpu  every node on the loop CPU, estimator and recorder time-shared: no copy of a sample has to
///            wake another CPU (on the testbed VM a cross-CPU wake-up costs 15-20 us in the sender)
///   shared   plant, wire, controller on the loop CPU; estimator, recorder time-shared on the others
///   split    plant on the loop CPU; wire and controller on another CPU, with the estimator and the
///            recorder (time-shared) there
///   fifo_any the nodes of the loop at SCHED_FIFO, no node bound to a CPU
///   none     every node time-shared on any CPU
/// Throws std::invalid_argument for an unknown plan, a priority outside 0 and 2..96 (the top of the range
/// is left to monitors such as bench_loop's stall monitor at 99) or no CPU.
std::map<NodeRole, Placement> realtime_placement(const std::string& plan, int priority,
                                                 const std::vector<int>& cpus);

/// Whether realtime_placement takes `plan`, and the plans it takes, listed ("one_cpu, shared, ...").
bool is_placement_plan(const std::string& plan);
std::string placement_plan_list();

/// Whether `priority` can be the loop's lowest: 0 (time-shared) or 2..96, so that the loop's priorities,
/// from priority - 1 to priority + 2, stay in 1..98.
bool is_loop_priority(int priority);

/// The placements a scenario's `scheduling:` section asks for, on `cpus` (empty: the CPUs this process may
/// use); empty without the section (every node keeps its own defaults). The launcher writes them into the
/// nodes' files and starts each node on its start CPUs.
std::map<NodeRole, Placement> scenario_placement(const Scenario& scenario, const std::vector<int>& cpus);

/// The placement of `role` in `plan` (the viewer is time-shared where the recorder is); none when the plan
/// is empty.
const Placement* placement_of(const std::map<NodeRole, Placement>& plan, NodeRole role);

/// What a placement sets in the configuration of the nodes that schedule themselves.
void apply_placement(plant::PlantNodeConfig& plant, const Placement& p);
void apply_placement(controller::ControllerRunConfig& controller, const Placement& p);
void apply_placement(wire::WireConfig& wire, const Placement& p);

/// The CPUs this process may run on, in increasing order.
std::vector<int> usable_cpus();

}  // namespace ntvarm::launch
