#include "ntvarm/node/common_node_options.hpp"

#include <cmath>
#include <stdexcept>

#include "ntvarm/node/node_logging.hpp"

namespace ntvarm {

unsigned CommonNodeOptions::domain_id(const CLI::App& app) const {
  return app.count("--domain") ? domain : domain_from_environment(0);
}

transport::TopicRemap CommonNodeOptions::topic_remap() const {
  return transport::TopicRemap::parse(remap_rules);
}

transport::ParticipantSettings CommonNodeOptions::participant(const std::string& node_name) const {
  transport::ParticipantSettings s = transport::node_settings(node_name, security_dir);
  s.run_id = run_id;
  return s;
}

void add_bus_options(CLI::App& app, CommonNodeOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id (default: NTVARM_DOMAIN_ID or 0)");
  app.add_flag("--no-loopback", o.no_loopback,
               "use Cyclone's default network configuration instead of loopback");
}

std::string check_run_id(const std::string& run_id) {
  // NodeStatus carries string<48>; the partition name is a pattern where * ? [ ] \ are special.
  constexpr std::size_t kLongest = 48;
  if (run_id.size() > kLongest)
    return "a run id has at most " + std::to_string(kLongest) + " characters, got " +
           std::to_string(run_id.size());
  if (run_id.find_first_of("*?[]\\") != std::string::npos)
    return "a run id may not hold * ? [ ] or \\ (DDS partition wildcards), got '" + run_id + "'";
  return "";
}

void add_identity_options(CLI::App& app, CommonNodeOptions& o) {
  CLI::Option* name = app.add_option("--name", o.name, o.name_help);
  if (!o.name.empty()) name->capture_default_str();
  app.add_option("--security", o.security_dir,
                 "DDS Security: use the identity --name from this folder (made by `ntv security init`)");
  app.add_option("--run-id", o.run_id, "the launch this node belongs to (its loop traffic's DDS partition)")
      ->check(CLI::Validator(check_run_id, "RUN_ID"));
}

void add_remap_option(CLI::App& app, CommonNodeOptions& o) {
  app.add_option("--remap", o.remap_rules,
                 "FROM=TO: use topic TO where the node would use FROM (repeatable)");
}

void add_log_level_option(CLI::App& app, CommonNodeOptions& o) {
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")->capture_default_str();
}

void add_common_node_options(CLI::App& app, CommonNodeOptions& o) {
  add_bus_options(app, o);
  add_identity_options(app, o);
  add_remap_option(app, o);
  add_log_level_option(app, o);
}

void add_config_file_options(CLI::App& app, ConfigFileOptions& o, const std::string& node_name) {
  app.add_option(
      "--config", o.path,
      "YAML configuration (`ntv describe node " + node_name + "`); options given as well override it");
  app.add_option("--restart", o.restart,
                 "the launcher's N-th restart, on the same file: outputs get .restartN (a controller resumes "
                 "its saved adaptive state)");
}

void add_robot_options(CLI::App& app, std::string& robot, std::uint32_t& robot_id) {
  app.add_option("--robot", robot, "built-in robot name or URDF path")->capture_default_str();
  app.add_option("--robot-id", robot_id, "robot id (DDS key)")->capture_default_str();
}

RobotReduction RobotReductionOptions::reduction() const {
  RobotReduction r;
  for (const std::string& item : lock) {
    const auto eq = item.find('=');
    std::size_t used = 0;
    double q = 0.0;
    if (eq != std::string::npos && eq > 0) {
      try {
        q = std::stod(item.substr(eq + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
    }
    if (used == 0 || used != item.size() - eq - 1 || !std::isfinite(q)) {
      throw std::invalid_argument("--lock expects JOINT=VALUE with a finite VALUE, got '" + item + "'");
    }
    r.lock.emplace_back(item.substr(0, eq), q);
  }
  if (!chain.empty()) {
    if (chain.size() != 2) throw std::invalid_argument("--chain expects BASE,TIP (two link names)");
    r.chain_base = chain[0];
    r.chain_tip = chain[1];
  }
  r.strict = strict;
  return r;
}

void add_robot_reduction_options(CLI::App& app, RobotReductionOptions& o) {
  app.add_option("--lock", o.lock, "joints held at a position, JOINT=VALUE comma separated")->delimiter(',');
  app.add_option("--chain", o.chain, "only the serial chain BASE,TIP (link names)")->delimiter(',');
  app.add_flag("--strict", o.strict, "refuse what would load with a warning");
}

}  // namespace ntvarm
