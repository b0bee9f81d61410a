// bench_loop --robots N: N two-link arms as keyed instances of one domain (robot_id 0..N-1), each with its
// own plant_node and controller_node, in lockstep. Every state reaches every controller and every command
// every plant (one topic, the robot id is the key), so the run also shows that nothing crosses over: each
// plant applies exactly one command per step, and each controller counts the other robots' states it
// ignored.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench_runs.hpp"
#include "node_processes.hpp"
#include "ntvarm/launch/json_file.hpp"

namespace ntvarm::bench {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Robot r holds its own set point, 0.1 rad from its neighbours' on each joint.
double target(int robot, int joint) { return joint == 0 ? 0.3 + 0.1 * robot : -0.4 + 0.1 * robot; }

}  // namespace

json run_robots(const RobotsOptions& o) {
  namespace fs = std::filesystem;
  // Two participants per robot and this process's one, within the loopback configuration's 24.
  constexpr int kMaxParticipants = 24;
  if (o.robots < 1 || 2 * o.robots + 1 > kMaxParticipants) {
    throw std::invalid_argument("--robots must be in 1.." + std::to_string((kMaxParticipants - 1) / 2));
  }
  fs::create_directories(o.dir);
  const std::string dom = std::to_string(o.domain);
  NodeStatusWatch watch(o.domain);
  NodeProcesses procs(o.dir);
  for (int r = 0; r < o.robots; ++r) {
    const std::string config = o.dir + "/controller_" + std::to_string(r) + ".yaml";
    std::ofstream(config) << "controllers: [{name: pd, type: pd_gravity, params: {kp: 400, kv: 80}}]\n"
                          << "trajectory: {joints: [{type: hold, value: " << target(r, 0)
                          << "}, {type: hold, value: " << target(r, 1) << "}]}\n";
    procs.start(
        "controller_" + std::to_string(r), o.bin_dir + "/controller_node",
        {"--domain", dom, "--robot-id", std::to_string(r), "--name", "controller_" + std::to_string(r),
         "--config", config, "--mode", "lockstep", "--log-level", "warn"});
  }
  std::string all_controllers;
  for (int r = 0; r < o.robots; ++r)
    all_controllers += (r ? ",controller_" : "controller_") + std::to_string(r);
  for (int r = 0; r < o.robots; ++r) {
    // No --source: only the robot id keeps the other robots' commands out. Every plant waits for every
    // controller by name (READY, state reader, command writer), so the runs start together. 16 busy processes
    // on two CPUs (and the retransmission of a sample the loopback dropped) can hold a command back beyond
    // the default 0.2 s lockstep timeout; a missed period would break the one-command-per-step check, so the
    // timeout is 2 s.
    procs.start("plant_" + std::to_string(r), o.bin_dir + "/plant_node",
                {"--domain",
                 dom,
                 "--robot-id",
                 std::to_string(r),
                 "--name",
                 "plant_" + std::to_string(r),
                 "--mode",
                 "lockstep",
                 "--dt",
                 std::to_string(o.dt),
                 "--duration",
                 std::to_string(o.duration),
                 "--summary",
                 o.dir + "/plant_" + std::to_string(r) + ".json",
                 "--peers",
                 all_controllers,
                 "--state-readers",
                 all_controllers,
                 "--command-writers",
                 all_controllers,
                 "--lockstep-timeout",
                 "2",
                 "--log-level",
                 "warn"});
  }
  const auto plants_done = [&] {
    watch.take();
    for (int r = 0; r < o.robots; ++r) {
      if (!procs.node("plant_" + std::to_string(r)).exit) return false;
    }
    return true;
  };
  const bool finished = procs.pump_until(plants_done, std::chrono::duration<double>(120.0 + o.duration * 60));
  // The controllers stop at their plant's FINISHED.
  procs.pump_until([&] { return procs.all_ended(); }, std::chrono::seconds(10));
  procs.stop_all(std::chrono::seconds(5));
  if (!finished) throw std::runtime_error("bench_loop --robots: the plants did not finish; see " + o.dir);

  const std::uint64_t expected = static_cast<std::uint64_t>(std::llround(o.duration / o.dt));
  json robots = json::array();
  double total_steps = 0.0;
  std::optional<Clock::time_point> first_start, last_end, last_start, first_end;
  bool all_ok = true;
  for (int r = 0; r < o.robots; ++r) {
    const std::string name = std::to_string(r);
    const json p = launch::read_json_file(o.dir + "/plant_" + name + ".json");
    json c = nullptr;
    try {
      c = json::parse(procs.node("controller_" + name).last_json);
    } catch (const json::exception&) {
    }
    if (p.is_null() || c.is_null()) {
      all_ok = false;
      robots.push_back({{"robot_id", r}, {"error", "no summary; see " + o.dir + "/logs"}});
      continue;
    }
    std::uint64_t rejected = 0;
    for (const auto& [k, v] : p["rejected"].items()) rejected += v.get<std::uint64_t>();
    const std::uint64_t steps = p["steps"], applied = p["commands_applied"];
    const double err = std::max(std::abs(p["final_q"][0].get<double>() - target(r, 0)),
                                std::abs(p["final_q"][1].get<double>() - target(r, 1)));
    // One command applied per step, none refused, none missing, and the controller saw the other robots'
    // states (the instances really share the topic) and no second writer of its own robot's.
    const bool ok = steps == expected && applied == steps && rejected == 0 && p["missed_periods"] == 0 &&
                    c["other_robot_states"].get<std::uint64_t>() > 0 && c["foreign_states"] == 0 &&
                    c["commands"].get<std::uint64_t>() >= steps;
    all_ok = all_ok && ok;
    total_steps += static_cast<double>(steps);
    robots.push_back({{"robot_id", r},
                      {"steps", steps},
                      {"commands_applied", applied},
                      {"rejected", rejected},
                      {"missed_periods", p["missed_periods"]},
                      {"late_commands", p["late_commands"]},
                      {"steps_per_s", static_cast<double>(steps) / p["wall_time_s"].get<double>()},
                      {"controller_commands", c["commands"]},
                      {"controller_other_robot_states", c["other_robot_states"]},
                      {"controller_foreign_states", c["foreign_states"]},
                      {"target", {target(r, 0), target(r, 1)}},
                      {"final_q", p["final_q"]},
                      {"max_target_error", err},
                      {"ok", ok}});
    const auto start = watch.when("plant_" + name, ntvarm_msg_NODE_RUNNING);
    const auto end = watch.when("plant_" + name, ntvarm_msg_NODE_FINISHED);
    if (start && end) {
      first_start = first_start ? std::min(*first_start, *start) : *start;
      last_start = last_start ? std::max(*last_start, *start) : *start;
      first_end = first_end ? std::min(*first_end, *end) : *end;
      last_end = last_end ? std::max(*last_end, *end) : *end;
    }
  }
  json out{{"robots", o.robots},          {"participants", 2 * o.robots + 1}, {"dt", o.dt},
           {"steps_per_robot", expected}, {"no_cross_talk", all_ok},          {"per_robot", robots}};
  if (first_start && last_end) {
    const double span = std::chrono::duration<double>(*last_end - *first_start).count();
    out["aggregate_steps_per_s"] = total_steps / span;
    out["span_s"] = span;
    // How long every robot ran at once (the aggregate is a rate of concurrent runs only if this is most of
    // the span).
    out["all_running_s"] = std::chrono::duration<double>(*first_end - *last_start).count();
  }
  return out;
}

}  // namespace ntvarm::bench
