#include "ntvarm/node/common_node_options.hpp"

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

void add_identity_options(CLI::App& app, CommonNodeOptions& o) {
  CLI::Option* name = app.add_option("--name", o.name, o.name_help);
  if (!o.name.empty()) name->capture_default_str();
  app.add_option("--security", o.security_dir,
                 "DDS Security: use the identity --name from this folder (made by `ntv security init`)");
  app.add_option("--run-id", o.run_id, "the launch this node belongs to (its loop traffic's DDS partition)");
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

void add_robot_options(CLI::App& app, std::string& robot, std::uint32_t& robot_id) {
  app.add_option("--robot", robot, "built-in robot name or URDF path")->capture_default_str();
  app.add_option("--robot-id", robot_id, "robot id (DDS key)")->capture_default_str();
}

}  // namespace ntvarm
