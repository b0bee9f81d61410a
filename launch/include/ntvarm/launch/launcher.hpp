// Runs a scenario's node set: starts the nodes in order, waits until they are ready, follows the run, stops
// everything at the end, on a stop request or as soon as one node fails, and writes the run folder.
//
// Run folder: scenario.yaml (as run: the file plus the domain and paths chosen), controller.yaml (and
// plant.yaml, recorder.yaml, wire.yaml, estimator.yaml), logs/<node>.log, plant.csv, plant_summary.json,
// commands.csv, estimates.csv, recording.mcap, wire_summary.json, memory.csv (each node's VmRSS/VmHWM every
// few seconds), summary.json.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {

struct LaunchOptions {
  std::string bin_dir;                  // where plant_node & co. are
  std::string runs_dir = "runs";        // the run folder is runs_dir/<name>-<date>-<time>
  std::string run_dir;                  // or exactly this folder (created; must be empty or new)
  std::optional<std::uint32_t> domain;  // overrides the scenario's
  double ready_timeout_s = 30.0;        // wall time for every node to report ready
  double stop_timeout_s = 10.0;         // wall time for a node to stop after SIGINT before SIGKILL
  bool progress = true;                 // progress lines on long runs
  // Every node's output on the console too (it always goes to logs/<node>.log); without it the console shows
  // only the nodes' warnings and errors.
  bool verbose = false;
  double memory_sample_period_s = 2.0;            // wall s between samples of each node's memory (0: none)
  std::function<void(const std::string&)> print;  // log lines (default: stderr)
  std::function<bool()> stop_requested;           // polled; true stops the run (default: never)
};

struct LaunchResult {
  bool success = false;  // the nodes ended well and the run itself went right (launch/run_verdict.hpp)
  bool nodes_completed = false;  // the node set ran to the end and every node ended well
  std::string run_dir;
  std::string failure;       // empty on success: "node 'controller' failed (exit status 1)", ...
  std::string summary_path;  // run_dir/summary.json (written also after a failure, as far as known)
};

/// Throws for what stops the run before anything starts (bad bin_dir, run folder exists, ...).
LaunchResult launch(const Scenario& scenario, const LaunchOptions& options);

}  // namespace ntvarm::launch
