// controller_node: hosts controllers of one robot on the DDS bus. See ntvarm/controller/controller_node.hpp.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>

#include "ntvarm/controller/controller_node.hpp"
#include "ntvarm/controller/python_controller.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/node/summary_file.hpp"

namespace {

using ntvarm::controller::ControllerSpec;
using ntvarm::controller::NodeConfig;

// "NAME=TYPE" or "TYPE" (then the name is the type).
ControllerSpec parse_controller_flag(const std::string& text) {
  ControllerSpec spec;
  const auto eq = text.find('=');
  spec.name = eq == std::string::npos ? text : text.substr(0, eq);
  spec.type = eq == std::string::npos ? text : text.substr(eq + 1);
  if (spec.name.empty() || spec.type.empty())
    throw std::invalid_argument("--controller '" + text + "': expected TYPE or NAME=TYPE");
  return spec;
}

// "NAME.KEY=v1,v2,..." or "NAME.KEY=name" (an enum's value)
void apply_param_flag(const std::string& text, NodeConfig& config) {
  const auto dot = text.find('.'), eq = text.find('=');
  if (dot == std::string::npos || eq == std::string::npos || dot > eq) {
    throw std::invalid_argument("--param '" + text + "': expected NAME.KEY=v1,v2,...");
  }
  const std::string name = text.substr(0, dot), key = text.substr(dot + 1, eq - dot - 1);
  std::vector<double> values;
  std::string rest = text.substr(eq + 1);
  const bool is_name = !rest.empty() &&
                       (std::isalpha(static_cast<unsigned char>(rest[0])) || rest[0] == '_') &&
                       rest != "inf" && rest.find(',') == std::string::npos;
  if (is_name) {
    for (ControllerSpec& spec : config.host.controllers) {
      if (spec.name == name) {
        spec.params[key] = rest;
        return;
      }
    }
    throw std::invalid_argument("--param '" + text + "': no controller named '" + name + "'");
  }
  std::size_t start = 0;
  while (start <= rest.size()) {
    const auto comma = rest.find(',', start);
    const std::string item =
        rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size())
      throw std::invalid_argument("--param '" + text + "': '" + item + "' is not a number");
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (ControllerSpec& spec : config.host.controllers) {
    if (spec.name == name) {
      spec.params[key] = values;
      return;
    }
  }
  throw std::invalid_argument("--param '" + text + "': no controller named '" + name + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"controller_node: hosts the controllers of one robot on the DDS bus"};
  std::vector<std::string> controllers, params;
  std::string trajectory;
  double frequency = 1.0, amplitude = 1.0, offset = 0.0;
  bool offset_given = false;
  ntvarm::controller::NodeOptions o;
  ntvarm::CommonNodeOptions common;
  common.name = o.node_name;
  common.name_help = "node name, also the commands' source";
  ntvarm::add_common_node_options(app, common);
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "controller");
  // Every declared field of the file is also a flag (ntvarm/controller/node_config.hpp); the hosted
  // controllers and the trajectory, typed lists in the file, have the shorthands below.
  const ntvarm::ConfigOptions flags(app, NodeConfig{});
  app.add_option("--controller", controllers, "TYPE or NAME=TYPE (repeatable; added to the configuration)");
  app.add_option("--param", params, "NAME.KEY=v1,v2,.. parameter of a configured controller (repeatable)");
  app.add_option("--trajectory", trajectory, "cosine, sine, step, minimum_jerk or hold, for every joint");
  app.add_option("--frequency", frequency, "trajectory frequency (cosine, sine)");
  app.add_option("--amplitude", amplitude, "trajectory amplitude (cosine, sine)");
  app.add_option("--offset", offset, "trajectory offset (cosine, sine)")->each([&](const std::string&) {
    offset_given = true;
  });
  app.add_flag("--enable-test-controllers", o.allow_test_controllers, "allow the test-only type nan_after");
  CLI11_PARSE(app, argc, argv);

  try {
    o.node_name = common.name;
    ntvarm::setup_node_logging(o.node_name, common.log_level);
    // The file, then what the command line gives over it, read as one mapping by the file's own reader.
    YAML::Node root = file.path.empty() ? YAML::Node(YAML::NodeType::Map) : ntvarm::load_yaml_file(file.path);
    for (const auto& kv : flags.given()) root[kv.first.as<std::string>()] = kv.second;
    if (!controllers.empty() || (file.path.empty() && !root["controllers"])) {
      YAML::Node list = root["controllers"] ? root["controllers"] : YAML::Node(YAML::NodeType::Sequence);
      if (controllers.empty()) controllers = {"pd_gravity"};
      for (const auto& text : controllers) {
        const ControllerSpec spec = parse_controller_flag(text);
        YAML::Node entry;
        entry["name"] = spec.name;
        entry["type"] = spec.type;
        list.push_back(entry);
      }
      root["controllers"] = list;
    }
    NodeConfig& c = o.config;
    c = ntvarm::controller::parse_node_config(root, file.path.empty() ? "command line" : file.path, "");
    const ntvarm::controller::ControllerRunConfig& r = c.run;
    o.model = ntvarm::load_robot(r.robot);
    o.robot_id = r.robot_id;
    o.lockstep = r.mode == "lockstep";
    o.duration = r.duration;
    o.command_log = r.log_commands;
    o.save_state = r.save_state;
    o.load_state = r.load_state;
    std::string summary_path = r.summary;
    o.status_every = static_cast<int>(c.status_every);
    o.state_writers = r.state_writers;
    o.estimate_writers = r.estimate_writers;
    o.command_readers = r.command_readers;
    o.max_step_gap = c.max_step_gap;
    o.estimate_timeout = c.estimate_timeout;
    o.estimate_wait_limit = c.estimate_wait_limit;
    o.estimate_give_up_after = r.estimate_give_up_after;
    o.observers = r.observers;
    o.restarted = file.restart > 0;
    if (file.restart > 0) {
      o.command_log = ntvarm::restart_output_path(o.command_log, file.restart);
      summary_path = ntvarm::restart_output_path(summary_path, file.restart);
      if (!o.save_state.empty() && std::filesystem::exists(o.save_state)) o.load_state = o.save_state;
    }
    for (const auto& text : params) apply_param_flag(text, c);
    if (c.host.active.empty()) c.host.active = c.host.controllers.front().name;
    if (!trajectory.empty()) {
      std::map<std::string, double> values;
      if (trajectory == "cosine" || trajectory == "sine") {
        values = {{"frequency", frequency}, {"amplitude", amplitude}};
        if (offset_given) values["offset"] = offset;
      } else if (app.count("--frequency") || app.count("--amplitude") || offset_given) {
        throw std::invalid_argument(
            "--frequency/--amplitude/--offset apply to cosine and sine only (use --config)");
      }
      c.trajectory = {ntvarm::controller::make_profile(trajectory, values)};
    }
    const std::string robot = r.robot;
    o.python_laws = [robot](const ntvarm::Model& model, const ntvarm::controller::PythonControllerParams& p) {
      return ntvarm::controller::make_python_controller(model, p, robot);
    };
    const int rt_priority = static_cast<int>(r.realtime_priority), rt_cpu = static_cast<int>(r.realtime_cpu);
    ntvarm::RealtimeGrant grant;
    if (rt_priority > 0 || rt_cpu >= 0) {
      // Before the node makes its participant, so the DDS threads inherit the class and the CPU.
      grant = ntvarm::enter_realtime(rt_priority, rt_priority > 0, rt_cpu);
      if (!grant.refused.empty()) spdlog::warn("{}: running without {}", o.node_name, grant.refused);
    }
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.topic_remap = common.topic_remap();
    o.participant = common.participant();
    ntvarm::controller::NodeSummary summary = ntvarm::controller::run_controller_node(o);
    summary.fifo_priority = grant.fifo_priority;
    summary.cpu = grant.cpu;
    summary.memory_locked = grant.memory_locked;
    const std::string text = summary.to_json();
    std::printf("%s\n", text.c_str());
    if (!summary_path.empty()) ntvarm::write_summary_file(summary_path, text);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
