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
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/node/writer_names.hpp"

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
  std::string robot = "thesis2link", mode = "lockstep", active;
  std::vector<std::string> controllers, params, shadow;
  std::string trajectory;
  std::map<std::string, double> profile_values;
  double frequency = 1.0, amplitude = 1.0, offset = 0.0;
  bool offset_given = false;
  int blend = -1;
  long long latency = -1, every = -1;
  ntvarm::controller::NodeOptions o;
  ntvarm::CommonNodeOptions common;
  common.name = o.node_name;
  common.name_help = "node name, also the commands' source";
  ntvarm::add_robot_options(app, robot, o.robot_id);
  ntvarm::add_common_node_options(app, common);
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "controller");
  app.add_option("--controller", controllers, "TYPE or NAME=TYPE (repeatable; added to the configuration)");
  app.add_option("--param", params, "NAME.KEY=v1,v2,.. parameter of a configured controller (repeatable)");
  app.add_option("--active", active, "controller active at the start (default: the first)");
  app.add_option("--shadow", shadow, "controllers run in shadow (repeatable)");
  app.add_option("--blend", blend, "default blend steps of a switch");
  app.add_option("--trajectory", trajectory, "cosine, sine, step, minimum_jerk or hold, for every joint");
  app.add_option("--frequency", frequency, "trajectory frequency (cosine, sine)");
  app.add_option("--amplitude", amplitude, "trajectory amplitude (cosine, sine)");
  app.add_option("--offset", offset, "trajectory offset (cosine, sine)")->each([&](const std::string&) {
    offset_given = true;
  });
  app.add_option("--estimate-latency", latency, "L: an estimate stamped k_e is used from step k_e + L on");
  app.add_option("--estimate-every", every, "the estimator's period in steps (0: do not wait for estimates)");
  app.add_option("--estimate-timeout", o.estimate_timeout, "wall time to wait for one estimate [s]")
      ->capture_default_str();
  app.add_option("--mode", mode, "lockstep (wait for estimates) or realtime")->capture_default_str();
  app.add_option("--duration", o.duration, "stop after the state at this simulated time [s] (0: no limit)")
      ->capture_default_str();
  app.add_option("--status-every", o.status_every, "steps between periodic status samples")
      ->capture_default_str();
  app.add_flag("--enable-test-controllers", o.allow_test_controllers, "allow the test-only type nan_after");
  app.add_option("--load-state", o.load_state, "start the active controller from this saved adaptive state");
  app.add_option("--save-state", o.save_state, "save the active controller's adaptive state here at the end");
  std::string summary_path;
  app.add_option("--summary", summary_path, "write the summary JSON (also printed at the end) here");
  app.add_option("--log-commands", o.command_log,
                 "write a CSV of (step, sim_time, controller, flags, tau) here");
  std::string state_writers, estimate_writers, command_readers;
  app.add_option("--state-writers", state_writers,
                 "take states only from these nodes (NAME,NAME; default: any)");
  app.add_option("--estimate-writers", estimate_writers,
                 "take estimates only from these nodes (default: any)");
  app.add_option(
      "--command-readers", command_readers,
      "before the first command, wait for the command readers of these nodes (default: the reader of the "
      "node whose state it answers)");
  app.add_option("--max-step-gap", o.max_step_gap, "drop a state or estimate whose step jumps further")
      ->capture_default_str();
  app.add_option("--estimate-wait-limit", o.estimate_wait_limit,
                 "lockstep: fail the run when an awaited estimate has not come after this long [s]")
      ->capture_default_str();
  app.add_option(
         "--estimate-give-up-after", o.estimate_give_up_after,
         "lockstep: go on without a late estimate, and stop waiting after this many in a row (0: never; "
         "the run is then timing-dependent)")
      ->capture_default_str();
  int rt_priority = 0, rt_cpu = -1;
  app.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority of the node's threads, with memory locked (0: time-shared)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", rt_cpu, "bind the node's threads to this CPU (-1: any)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    o.node_name = common.name;
    ntvarm::setup_node_logging(o.node_name, common.log_level);
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.topic_remap = common.topic_remap();
    o.participant = common.participant();
    o.state_writers = ntvarm::node::split_names(state_writers);
    o.estimate_writers = ntvarm::node::split_names(estimate_writers);
    o.command_readers = ntvarm::node::split_names(command_readers);
    if (mode != "lockstep" && mode != "realtime")
      throw std::invalid_argument("--mode must be lockstep or realtime");
    o.lockstep = mode == "lockstep";
    o.model = ntvarm::load_robot(robot);
    NodeConfig& c = o.config;
    if (!file.path.empty()) {
      c = ntvarm::controller::load_node_config(file.path);
      // What the launcher filled in; an option given on the command line as well wins.
      const ntvarm::controller::ControllerRunConfig& r = c.run;
      if (!app.count("--robot") && !r.robot.empty() && r.robot != robot) {
        robot = r.robot;
        o.model = ntvarm::load_robot(robot);
      }
      if (!app.count("--mode")) o.lockstep = r.mode == "lockstep";
      if (!app.count("--duration")) o.duration = r.duration;
      if (!app.count("--log-commands")) o.command_log = r.log_commands;
      if (!app.count("--save-state")) o.save_state = r.save_state;
      if (!app.count("--load-state")) o.load_state = r.load_state;
      if (!app.count("--summary")) summary_path = r.summary;
      if (!app.count("--rt-priority")) rt_priority = static_cast<int>(r.realtime_priority);
      if (!app.count("--cpu")) rt_cpu = static_cast<int>(r.realtime_cpu);
    }
    if (file.restart > 0) {
      o.command_log = ntvarm::restart_output_path(o.command_log, file.restart);
      summary_path = ntvarm::restart_output_path(summary_path, file.restart);
      if (!o.save_state.empty() && std::filesystem::exists(o.save_state)) o.load_state = o.save_state;
    }
    if (file.path.empty() && controllers.empty()) controllers = {"pd_gravity"};
    for (const auto& text : controllers) c.host.controllers.push_back(parse_controller_flag(text));
    for (const auto& text : params) apply_param_flag(text, c);
    if (!active.empty()) {
      c.host.active = active;
    } else if (c.host.active.empty()) {
      c.host.active = c.host.controllers.front().name;
    }
    for (const auto& name : shadow) c.host.shadow.push_back(name);
    if (blend >= 0) c.host.blend_steps = static_cast<std::uint32_t>(blend);
    if (latency >= 0) c.host.estimate_latency_steps = static_cast<std::uint64_t>(latency);
    if (every >= 0) c.estimate_every = static_cast<std::uint64_t>(every);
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
    o.python_laws = [robot](const ntvarm::Model& model, const ntvarm::controller::PythonControllerParams& p) {
      return ntvarm::controller::make_python_controller(model, p, robot);
    };
    ntvarm::RealtimeGrant grant;
    if (rt_priority > 0 || rt_cpu >= 0) {
      // Before the node makes its participant, so the DDS threads inherit the class and the CPU.
      grant = ntvarm::enter_realtime(rt_priority, rt_priority > 0, rt_cpu);
      if (!grant.refused.empty()) spdlog::warn("{}: running without {}", o.node_name, grant.refused);
    }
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
