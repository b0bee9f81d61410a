// The command-line options every node executable takes the same way: where it is on the bus (--domain,
// --no-loopback), who it is (--name, --security), topic remapping (--remap), the log level (--log-level) and,
// for the nodes of one robot, --robot and --robot-id. Declared once here so that the flags, their defaults
// and their help stay the same in every node.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/topic_remap.hpp"

namespace ntvarm {

struct CommonNodeOptions {
  std::string name;  // --name; the node's default before parsing (empty: the node decides later)
  std::string name_help = "node name (logs, status)";
  unsigned domain = 0;  // --domain; 0 until parsed (see domain_id)
  bool no_loopback = false;
  std::string security_dir;
  std::string run_id;  // --run-id: the launch the node belongs to (ParticipantSettings::run_id)
  std::vector<std::string> remap_rules;
  std::string log_level = "info";

  /// The domain given with --domain, else NTVARM_DOMAIN_ID, else 0. `app` is the one the options were added
  /// to.
  unsigned domain_id(const CLI::App& app) const;
  bool loopback() const { return !no_loopback; }
  /// Throws std::invalid_argument for a malformed --remap rule.
  transport::TopicRemap topic_remap() const;
  /// The participant's settings for `node_name` (announced; with --security, its identity).
  transport::ParticipantSettings participant(const std::string& node_name) const;
  transport::ParticipantSettings participant() const { return participant(name); }
};

/// --domain and --no-loopback.
void add_bus_options(CLI::App& app, CommonNodeOptions& o);
/// --name (with o.name_help), --security and --run-id (checked by check_run_id).
void add_identity_options(CLI::App& app, CommonNodeOptions& o);
/// Why `run_id` cannot name a run on the bus (empty: it can): longer than NodeStatus carries (48 characters,
/// and the nodes compare it whole), or holding a character DDS reads as a partition wildcard.
std::string check_run_id(const std::string& run_id);
/// --remap FROM=TO (repeatable).
void add_remap_option(CLI::App& app, CommonNodeOptions& o);
/// --log-level.
void add_log_level_option(CLI::App& app, CommonNodeOptions& o);
/// All of the above, in that order.
void add_common_node_options(CLI::App& app, CommonNodeOptions& o);

/// A node that reads a declared configuration: --config FILE (`ntv describe node NAME`; options given as well
/// override it) and --restart N (the launcher's N-th restart, on the same file: outputs get .restartN).
struct ConfigFileOptions {
  std::string path;
  unsigned restart = 0;
};
void add_config_file_options(CLI::App& app, ConfigFileOptions& o, const std::string& node_name);

/// --robot (a built-in robot's name or a URDF path) and --robot-id (the DDS key of the robot's samples).
void add_robot_options(CLI::App& app, std::string& robot, std::uint32_t& robot_id);

/// How a loaded robot is reduced (docs/robots.md), as the command line gives it: --lock JOINT=VALUE,...,
/// --chain BASE,TIP and --strict.
struct RobotReductionOptions {
  std::vector<std::string> lock;   // JOINT=VALUE
  std::vector<std::string> chain;  // BASE, TIP
  bool strict = false;

  /// Throws std::invalid_argument for a malformed --lock or --chain.
  RobotReduction reduction() const;
};
void add_robot_reduction_options(CLI::App& app, RobotReductionOptions& o);

}  // namespace ntvarm
