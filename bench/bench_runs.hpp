// The two node-set benchmarks of bench_loop beyond the plant + trivial peer loop: the full node set in
// realtime mode (--full) and several robots in one domain in lockstep (--robots N).
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace ntvarm::bench {

struct FullNodeSetOptions {
  std::string bin_dir;  // plant_node, controller_node, ... are here
  std::string dir;      // the run's files (node files, logs, plant.csv, recording.mcap)
  std::uint32_t domain = 0;
  double seconds = 60.0;  // simulated = wall seconds at 1 kHz
  int rt_priority = 70;   // SCHED_FIFO priority of the loop's lowest node (2..96; 0: all time-shared)
  // Where the nodes run: a plan of launch::realtime_placement (launch/placement.hpp), the loop's nodes at
  // SCHED_FIFO rt_priority + 2 (plant), + 1 (wire) and + 0 (controller) on the last CPU.
  std::string plan = "one_cpu";
  std::string impair;         // wire impairment of the relayed state ("": none), e.g. "noise_q=0.0001"
  bool stall_monitor = true;  // a SCHED_FIFO 99 thread per CPU timing how long the CPU stalls
  double stall_threshold_ms = 1.0;
  double stall_period_ms = 2.0;   // how often the stall monitor wakes (it sees every stall longer than this)
  double stall_baseline_s = 0.0;  // the monitor alone this long before the nodes start (0: not)
  // The live view too: viz_node in the node set, and one client (node viz_subscriber.mjs, the official npm
  // client from js_dir/node_modules) subscribed to every channel it serves.
  bool viz = false;
  std::string node_program = "/usr/bin/node";  // started without a PATH search
  std::string viz_client_script;
  std::string js_dir;
};

/// Runs the full node set (plant, wire, controller with two shadow controllers, estimator every 10 steps,
/// recorder) for `seconds` in realtime at 1 kHz and returns the figures (deadline misses, latency, the CPU
/// share of every node, stalls of the machine). Throws std::runtime_error when the node set fails.
nlohmann::json run_full_node_set(const FullNodeSetOptions& options);

struct FullLockstepOptions {
  // The builds to compare, as (label, bin folder), run interleaved A B B A ...
  std::vector<std::pair<std::string, std::string>> builds;
  // The CPUs a build's nodes start on (by label; none: the CPUs this process may use), so that a placement
  // is compared side by side like a build.
  std::map<std::string, std::vector<int>> build_cpus;
  // The background_nice of a build's scenario (by label; none: the scenario's default).
  std::map<std::string, int> build_nice;
  std::string dir;
  std::uint32_t domain = 0;
  std::uint64_t steps = 5000;  // per timed run
  int reps = 3;                // timed runs per build
  // One more run per build with every node under callgrind (valgrind at this path), this many steps.
  bool callgrind = false;
  std::uint64_t callgrind_steps = 1000;
  std::string valgrind = "/usr/bin/valgrind";
};

/// The full node set (as run_full_node_set, but in lockstep and unimpaired) of each build: steps/s and every
/// node's CPU time per step (medians over the repetitions), the rate ratio of the last build to the first,
/// whether every run wrote the same plant.csv, and with `callgrind` each node's instructions per step.
nlohmann::json run_full_lockstep(const FullLockstepOptions& options);

struct RobotsOptions {
  std::string bin_dir, dir;
  std::uint32_t domain = 0;
  int robots = 8;
  double dt = 1e-3;
  double duration = 5.0;  // simulated seconds per robot
};

/// N thesis2link arms as keyed instances (robot_id 0..N-1) in one domain, each with its own plant_node and
/// controller_node (PD plus gravity holding a target of its own), in lockstep; returns the aggregate and
/// per-robot rates and the cross-talk checks.
nlohmann::json run_robots(const RobotsOptions& options);

}  // namespace ntvarm::bench
