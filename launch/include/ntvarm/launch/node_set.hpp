// The processes a scenario runs and their command lines: pure, so the command lines are testable without
// starting anything.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::launch {

enum class NodeRole { recorder, viz, wire, estimator, controller, plant };

struct NodeSpec {
  std::string name;  // also the log prefix and the DDS node name
  NodeRole role;
  std::string program;  // absolute path
  std::vector<std::string> args;
  // The run ends when the plant finishes; nodes that stop by themselves at the duration (controller,
  // estimator) are waited for, the others (recorder, wire) are stopped with SIGINT.
  bool stops_by_itself = false;
  // The CPUs it starts on (empty: the launcher's); it keeps them unless it binds itself elsewhere.
  std::vector<int> start_cpus;
  // The node's configuration file in the run folder, started as --config FILE plus the common flags (empty:
  // the node takes everything on its command line). A restart starts it again on the same file with
  // --restart N.
  std::string config_file;
  // Nice levels it starts below the launcher: the scenario's background_nice for the nodes outside the loop.
  int nice = 0;
};

// Where a run's files go (all inside one folder).
struct RunFiles {
  std::string dir;
  std::string run_id;  // every node gets it (--run-id): its loop traffic's partition; empty: none
  std::string path(const std::string& file) const { return dir + "/" + file; }
};

// Topic names of the side behind the wire (controller, estimator) when a wire is configured.
inline constexpr const char* kWirePrefix = "wire/";

/// The nodes in start order: recorder, viz, wire, estimator, controller, plant. `bin_dir` holds the
/// executables. The nodes' files (<run>/<node>.yaml) are named, not written, here. With the scenario's
/// `scheduling`, the nodes start on the CPUs scenario_placement (placement.hpp) gives them on `cpus` (empty:
/// the CPUs this process may use); their priorities and own CPUs are in their files.
std::vector<NodeSpec> node_set(const Scenario& scenario, const RunFiles& files, const std::string& bin_dir,
                               std::uint32_t domain, const std::vector<int>& cpus = {});

/// Every node's configuration file in the run folder: <run>/<node>.yaml. `cpus` as for node_set (give both
/// the same).
void write_node_files(const Scenario& scenario, const RunFiles& files, const std::vector<int>& cpus = {});

/// The nodes' configuration files: the scenario's section, completed with what the launcher decides (robot,
/// step, duration, mode, seeds, the run folder's output paths, and with `scheduling` the priorities and CPUs
/// of scenario_placement on `cpus`).
YAML::Node controller_file(const Scenario& scenario, const RunFiles& files,
                           const std::vector<int>& cpus = {});
YAML::Node estimator_file(const Scenario& scenario, const RunFiles& files);
YAML::Node plant_file(const Scenario& scenario, const RunFiles& files, const std::vector<int>& cpus = {});
YAML::Node recorder_file(const Scenario& scenario, const RunFiles& files);
YAML::Node wire_file(const Scenario& scenario, const RunFiles& files, const std::vector<int>& cpus = {});
YAML::Node viz_file(const Scenario& scenario, const RunFiles& files);

const char* role_name(NodeRole role);
/// Whether a role is outside the loop's path: the estimator (its estimates are awaited only every
/// `estimator.every` steps), the recorder and the viewer. These start background_nice levels lower.
bool is_background(NodeRole role);

}  // namespace ntvarm::launch
