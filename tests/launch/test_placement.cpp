// Where the nodes of a realtime run go: the priority ladder along the state's path, the CPU plans, the
// settings each node's file is given, and a child started on the CPUs asked for.

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/launch/placement.hpp"

namespace ntvarm::launch {
namespace {

using R = NodeRole;

// plant > wire > controller > the plant's state writes; the observers time-shared.
TEST(Placement, LadderFollowsTheStatesPath) {
  for (const char* plan : {"one_cpu", "shared", "split", "fifo_any"}) {
    const auto p = realtime_placement(plan, 40, {0, 1});
    EXPECT_EQ(p.at(R::plant).priority, 42) << plan;
    EXPECT_EQ(p.at(R::wire).priority, 41) << plan;
    EXPECT_EQ(p.at(R::controller).priority, 40) << plan;
    EXPECT_EQ(p.at(R::plant).state_write_priority, 39) << plan;
    EXPECT_EQ(p.at(R::estimator).priority, 0) << plan;
    EXPECT_EQ(p.at(R::recorder).priority, 0) << plan;
  }
  for (const auto& [role, placed] : realtime_placement("none", 40, {0, 1})) {
    EXPECT_EQ(placed.priority, 0) << role_name(role);
    EXPECT_EQ(placed.own_cpu, -1) << role_name(role);
    EXPECT_TRUE(placed.start_cpus.empty()) << role_name(role);
  }
  // Priority 0: the plans' CPUs, nothing at SCHED_FIFO.
  for (const auto& [role, placed] : realtime_placement("one_cpu", 0, {0, 1})) {
    EXPECT_EQ(placed.priority, 0) << role_name(role);
    EXPECT_EQ(placed.state_write_priority, 0) << role_name(role);
  }
}

TEST(Placement, PlansPutTheLoopOnTheLastCpu) {
  const std::vector<int> cpus{2, 5, 7};
  const auto one = realtime_placement("one_cpu", 70, cpus);
  EXPECT_EQ(one.at(R::plant).own_cpu, 7);
  EXPECT_EQ(one.at(R::controller).own_cpu, 7);
  for (R r : {R::wire, R::estimator, R::recorder}) EXPECT_EQ(one.at(r).start_cpus, std::vector<int>{7});

  const auto shared = realtime_placement("shared", 70, cpus);
  EXPECT_EQ(shared.at(R::plant).own_cpu, 7);
  EXPECT_EQ(shared.at(R::wire).start_cpus, std::vector<int>{7});
  EXPECT_EQ(shared.at(R::estimator).start_cpus, (std::vector<int>{2, 5}));
  EXPECT_EQ(shared.at(R::recorder).start_cpus, (std::vector<int>{2, 5}));

  const auto split = realtime_placement("split", 70, cpus);
  EXPECT_EQ(split.at(R::plant).own_cpu, 7);
  EXPECT_EQ(split.at(R::controller).own_cpu, 2);
  EXPECT_EQ(split.at(R::wire).start_cpus, std::vector<int>{2});

  const auto any = realtime_placement("fifo_any", 70, cpus);
  for (const auto& [role, placed] : any) {
    EXPECT_EQ(placed.own_cpu, -1) << role_name(role);
    EXPECT_TRUE(placed.start_cpus.empty()) << role_name(role);
  }
  // One CPU: the "other" CPUs are that one too.
  EXPECT_EQ(realtime_placement("shared", 70, {0}).at(R::estimator).start_cpus, std::vector<int>{0});
}

TEST(Placement, RefusesWhatCannotBePlaced) {
  for (int priority : {-1, 1, 97, 99}) {
    EXPECT_THROW(realtime_placement("one_cpu", priority, {0, 1}), std::invalid_argument) << priority;
  }
  EXPECT_NO_THROW(realtime_placement("one_cpu", 2, {0, 1}));
  EXPECT_NO_THROW(realtime_placement("one_cpu", 96, {0, 1}));
  EXPECT_THROW(realtime_placement("one_cpu", 70, {}), std::invalid_argument);
  try {
    realtime_placement("two_cpus", 70, {0, 1});
    FAIL() << "an unknown plan was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("two_cpus"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one_cpu"), std::string::npos) << e.what();
  }
}

TEST(Placement, NodesGetTheirSettings) {
  const auto plan = realtime_placement("one_cpu", 70, {0, 1});
  plant::PlantNodeConfig plant;
  apply_placement(plant, plan.at(R::plant));
  EXPECT_EQ(plant.realtime_priority, 72u);
  EXPECT_EQ(plant.realtime_cpu, 1);
  EXPECT_EQ(plant.state_write_priority, 69u);
  EXPECT_TRUE(plant.lock_memory);
  controller::ControllerRunConfig controller;
  apply_placement(controller, plan.at(R::controller));
  EXPECT_EQ(controller.realtime_priority, 70u);
  EXPECT_EQ(controller.realtime_cpu, 1);
  wire::WireConfig wire;
  apply_placement(wire, plan.at(R::wire));
  EXPECT_EQ(wire.realtime_priority, 71);
  // Time-shared, the plant does not lock its memory (a locked heap is for a SCHED_FIFO node).
  plant::PlantNodeConfig shared_plant;
  apply_placement(shared_plant, realtime_placement("none", 70, {0, 1}).at(R::plant));
  EXPECT_EQ(shared_plant.realtime_priority, 0u);
  EXPECT_EQ(shared_plant.realtime_cpu, -1);
  EXPECT_FALSE(shared_plant.lock_memory);
  EXPECT_EQ(shared_plant.state_write_priority, 0u);
  // The viewer is placed where the recorder is.
  EXPECT_EQ(placement_of(plan, R::viz), placement_of(plan, R::recorder));
  EXPECT_EQ(placement_of({}, R::plant), nullptr);
}

// What /proc/self/status says of a child's allowed CPUs.
std::string child_cpus(const std::vector<int>& cpus) {
  ChildProcess child("/bin/sh", {"-c", "grep Cpus_allowed_list /proc/self/status"}, {}, cpus);
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (child.output_fd() >= 0 && std::chrono::steady_clock::now() < deadline) {
    for (const std::string& line : child.read_lines()) out += line;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return out;
}

TEST(Placement, ChildStartsOnTheCpusAskedFor) {
  const std::vector<int> cpus = usable_cpus();
  ASSERT_FALSE(cpus.empty());
  EXPECT_EQ(child_cpus({cpus.back()}), "Cpus_allowed_list:\t" + std::to_string(cpus.back()));
  if (cpus.size() > 1) {
    EXPECT_EQ(child_cpus({cpus.front()}), "Cpus_allowed_list:\t" + std::to_string(cpus.front()));
  }
  // Empty: the launcher's own CPUs.
  std::ifstream status("/proc/self/status");
  std::string line, mine;
  while (std::getline(status, line)) {
    if (line.rfind("Cpus_allowed_list:", 0) == 0) mine = line;
  }
  ASSERT_FALSE(mine.empty());
  EXPECT_EQ(child_cpus({}), mine);
  // A CPU this process may not use is refused before anything starts.
  EXPECT_THROW(ChildProcess("/bin/true", {}, {}, {CPU_SETSIZE - 1}), std::runtime_error);
  EXPECT_THROW(ChildProcess("/bin/true", {}, {}, {-1}), std::runtime_error);
}

}  // namespace
}  // namespace ntvarm::launch
