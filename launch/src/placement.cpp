#include "ntvarm/launch/placement.hpp"

#include <sched.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace ntvarm::launch {

namespace {
const char* const kPlans[] = {"one_cpu", "shared", "split", "fifo_any", "none"};
}  // namespace

bool is_placement_plan(const std::string& plan) {
  return std::find(std::begin(kPlans), std::end(kPlans), plan) != std::end(kPlans);
}

std::string placement_plan_list() {
  std::string list;
  for (const char* p : kPlans) list += (list.empty() ? "" : ", ") + std::string(p);
  return list;
}

bool is_loop_priority(int priority) { return priority == 0 || (priority >= 2 && priority <= 96); }

// The ladder plant > wire > controller > the plant while it writes the state (its DDS threads take the
// commands at its priority): each hop's receiver but one then preempts its sender as soon as its own copy
// is sent, and a writer sends the loop's copy before the observers' (ParticipantSettings::observer), so the
// observers' copies and the work a sender does after its write wait until the command is in. The exception
// is the wired state (wire -> controller): the wire stays above the controller, so that the command's hop
// into the wire does not wait for the controller's shadows and copies. Measured against equal priorities:
// the command's hop into the wire 130 -> 68 us (p50, one CPU).
std::map<NodeRole, Placement> realtime_placement(const std::string& plan, int priority,
                                                 const std::vector<int>& cpus) {
  if (!is_loop_priority(priority)) {
    throw std::invalid_argument(
        "the loop's priority must be 0 or in 2..96 (the loop takes it from it - 1 to it + 2), got " +
        std::to_string(priority));
  }
  if (cpus.empty()) throw std::invalid_argument("no CPU to place the nodes on");
  const int loop_cpu = cpus.back();
  std::vector<int> others(cpus.begin(), cpus.end() - 1);
  if (others.empty()) others.push_back(loop_cpu);
  const int ladder = priority > 0 ? 1 : 0;
  const int plant = priority + 2 * ladder, wire = priority + ladder, controller = priority;
  const int write = priority > 0 ? priority - 1 : 0;
  using R = NodeRole;
  if (plan == "one_cpu") {
    return {{R::plant, {plant, loop_cpu, {}, write}},
            {R::controller, {controller, loop_cpu, {}}},
            {R::wire, {wire, -1, {loop_cpu}}},
            {R::estimator, {0, -1, {loop_cpu}}},
            {R::recorder, {0, -1, {loop_cpu}}}};
  }
  if (plan == "shared") {
    return {{R::plant, {plant, loop_cpu, {}, write}},
            {R::controller, {controller, loop_cpu, {}}},
            {R::wire, {wire, -1, {loop_cpu}}},
            {R::estimator, {0, -1, others}},
            {R::recorder, {0, -1, others}}};
  }
  if (plan == "split") {
    return {{R::plant, {plant, loop_cpu, {}, write}},
            {R::controller, {controller, others.front(), {}}},
            {R::wire, {wire, -1, {others.front()}}},
            {R::estimator, {0, -1, others}},
            {R::recorder, {0, -1, others}}};
  }
  if (plan == "fifo_any") {
    return {{R::plant, {plant, -1, {}, write}},
            {R::controller, {controller, -1, {}}},
            {R::wire, {wire, -1, {}}},
            {R::estimator, {0, -1, {}}},
            {R::recorder, {0, -1, {}}}};
  }
  if (plan == "none") {
    return {{R::plant, {0, -1, {}}},
            {R::controller, {0, -1, {}}},
            {R::wire, {0, -1, {}}},
            {R::estimator, {0, -1, {}}},
            {R::recorder, {0, -1, {}}}};
  }
  throw std::invalid_argument("unknown placement '" + plan + "' (known: " + placement_plan_list() + ")");
}

std::map<NodeRole, Placement> scenario_placement(const Scenario& s, const std::vector<int>& cpus) {
  if (!s.scheduling) return {};
  return realtime_placement(s.scheduling->placement, s.scheduling->priority,
                            cpus.empty() ? usable_cpus() : cpus);
}

const Placement* placement_of(const std::map<NodeRole, Placement>& plan, NodeRole role) {
  const auto it = plan.find(role == NodeRole::viz ? NodeRole::recorder : role);
  return it == plan.end() ? nullptr : &it->second;
}

void apply_placement(plant::PlantNodeConfig& plant, const Placement& p) {
  plant.realtime_priority = static_cast<std::uint64_t>(p.priority);
  plant.realtime_cpu = p.own_cpu;
  plant.state_write_priority = static_cast<std::uint64_t>(p.state_write_priority);
  plant.lock_memory = p.priority > 0;  // locked memory is for a node that runs at SCHED_FIFO
}

void apply_placement(controller::ControllerRunConfig& controller, const Placement& p) {
  controller.realtime_priority = static_cast<std::uint64_t>(p.priority);
  controller.realtime_cpu = p.own_cpu;
}

void apply_placement(wire::WireConfig& wire, const Placement& p) { wire.realtime_priority = p.priority; }

std::vector<int> usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  return cpus;
}

}  // namespace ntvarm::launch
