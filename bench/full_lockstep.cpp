// bench_loop --full-lockstep: the full node set of a scenario in lockstep (plant, wire, controller with two
// shadows, estimator every 10 steps, recorder), from one or several builds' bin folders, interleaved
// A B B A ... so that a drift of the shared machine's load hits every build alike. Per run: steps/s and each
// node's CPU time per step; with --callgrind, one more run per build with every node under callgrind,
// whose counters are zeroed when the plant starts its run and dumped when it finishes, so that the
// instructions per step of each node (all its threads) do not depend on the machine's load.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <thread>

#include "bench_runs.hpp"
#include "cpu_times.hpp"
#include "full_loop_sections.hpp"
#include "node_processes.hpp"
#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/launch/delivery.hpp"
#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/node_set.hpp"
#include "ntvarm/launch/scenario.hpp"

namespace ntvarm::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kDt = 0.001;

// `nice`: the scenario's background_nice (none: its default).
std::string scenario_text(std::uint64_t steps, std::optional<int> nice) {
  return "name: bench_full_lockstep\n"
         "robot: thesis2link\n"
         "dt: " +
         std::to_string(kDt) + "\nduration: " + std::to_string(static_cast<double>(steps) * kDt) +
         "\n"
         "mode: lockstep\n"
         "seed: 1\n" +
         (nice ? "background_nice: " + std::to_string(*nice) + "\n" : std::string()) + full_loop_sections() +
         "wire: {}\n";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double round_to(double v, double unit) { return std::round(v / unit) * unit; }

// Runs `callgrind_control ARG PID` and waits for it: zeroing or dumping a node's counters. Returns false when
// the node ended first (`ended`): a controller or an estimator stops by itself at the run's end, maybe while
// it is asked for its dump, and then answers nothing; its exit dump is all there is.
bool callgrind_control(const std::string& arg, pid_t pid, const std::string& log,
                       const std::function<bool()>& ended) {
  launch::ChildProcess c("/usr/bin/callgrind_control", {arg, std::to_string(pid)});
  const auto give_up = Clock::now() + std::chrono::seconds(60);
  std::ofstream out(log, std::ios::app);
  while (Clock::now() < give_up) {
    for (const std::string& line : c.read_lines()) out << line << '\n';
    if (const auto e = c.poll_exit()) {
      if (e->success()) return true;
      if (ended()) return false;
      throw std::runtime_error("callgrind_control " + arg + " failed: " + e->describe());
    }
    if (ended()) {
      c.send(SIGKILL);
      out << "callgrind_control " << arg << ' ' << pid << ": the node ended first\n";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  c.send(SIGKILL);
  throw std::runtime_error("callgrind_control " + arg + " did not return");
}

// Whether `program sub --help` lists `option`.
bool help_mentions(const std::string& program, const std::string& sub, const std::string& option) {
  launch::ChildProcess c(program, {sub, "--help"});
  std::string text;
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < give_up) {
    for (const std::string& line : c.read_lines()) text += line + "\n";
    if (c.poll_exit()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (const std::string& line : c.read_lines()) text += line + "\n";
  return text.find(option) != std::string::npos;
}

// The instructions of a callgrind dump ("totals: N" or "summary: N").
double callgrind_total(const std::string& file) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    for (const char* key : {"totals: ", "summary: "}) {
      if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size()));
    }
  }
  throw std::runtime_error("no totals in " + file);
}

struct RunResult {
  double steps_per_s = 0.0;
  std::uint64_t steps = 0;
  std::map<std::string, double> cpu_us_per_step;
  std::map<std::string, double> voluntary_switches_per_step;  // its threads blocked (waited) this often
  std::map<std::string, double> instructions_per_step;        // --callgrind only
  std::vector<std::string>
      instructions_include_exit;  // nodes that ended before their dump: theirs is the exit's
  json plant;                     // the plant's summary
  json delivery;
  std::string plant_csv;
};

RunResult run_once(const FullLockstepOptions& o, const std::string& bin_dir, const std::vector<int>& cpus,
                   std::optional<int> nice, const std::string& dir, bool callgrind) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::uint64_t steps = callgrind ? o.callgrind_steps : o.steps;
  const launch::Scenario scenario =
      launch::parse_scenario(YAML::Load(scenario_text(steps, nice)), "<bench_loop --full-lockstep>", dir);
  const launch::RunFiles files{fs::absolute(dir).string(), "bench-" + std::to_string(getpid())};
  launch::write_node_files(scenario, files);
  std::vector<launch::NodeSpec> specs = launch::node_set(scenario, files, bin_dir, o.domain);
  NodeStatusWatch watch(o.domain);
  NodeProcesses procs(dir);
  const auto fail = [&](const std::string& what) {
    procs.stop_all(std::chrono::seconds(5));
    throw std::runtime_error("bench_loop --full-lockstep: " + what + "; see " + dir + "/logs");
  };
  // Under callgrind a node runs some 50 times slower: the plant waits as long as it takes (lockstep).
  const auto ready_timeout = std::chrono::seconds(callgrind ? 300 : 30);
  std::vector<std::string> started;
  for (launch::NodeSpec& spec : specs) {
    std::string program = spec.program;
    std::vector<std::string> args = spec.args;
    // A recorder from before --batch-ms records as it did then, without it.
    if (spec.role == launch::NodeRole::recorder && !help_mentions(program, "record", "--batch-ms")) {
      const auto at = std::find(args.begin(), args.end(), "--batch-ms");
      if (at != args.end()) args.erase(at, at + 2);
    }
    if (spec.role == launch::NodeRole::plant && callgrind) {
      args.insert(args.end(), {"--lockstep-timeout", "60"});
    }
    if (callgrind) {
      args.insert(args.begin(), {"--tool=callgrind",
                                 "--callgrind-out-file=" + files.path("callgrind." + spec.name), program});
      program = o.valgrind;
    }
    if (spec.role == launch::NodeRole::plant) {
      // As the launcher does: the plant once every other node is ready (a node's READY waits for the peers
      // it needs, some of which start after it).
      for (const std::string& name : started) {
        NodeProcesses::Node& node = procs.node(name);
        if (!procs.pump_until(
                [&] {
                  watch.take();
                  return watch.ready(name) || node.exit.has_value();
                },
                ready_timeout) ||
            node.exit)
          fail("node '" + name + "' was not ready");
      }
      procs.start(spec.name, program, args, cpus, spec.nice);
      break;
    }
    procs.start(spec.name, program, args, cpus, spec.nice);
    started.push_back(spec.name);
  }
  NodeProcesses::Node& plant = procs.node("plant");
  if (!procs.pump_until(
          [&] {
            watch.take();
            return watch.has("plant", ntvarm_msg_NODE_RUNNING) || plant.exit.has_value();
          },
          ready_timeout * 2) ||
      plant.exit)
    fail("the plant did not start its run");
  const auto cpu_now = [&] {
    std::map<std::string, double> t;
    for (auto& n : procs.nodes()) {
      if (const auto s = process_cpu_s(n->process.pid())) t[n->name] = *s;
    }
    return t;
  };
  if (callgrind) {
    for (auto& n : procs.nodes())
      if (!callgrind_control("-z", n->process.pid(), dir + "/logs/callgrind_control.log",
                             [&] { return n->process.poll_exit().has_value(); }))
        fail("node '" + n->name + "' ended before its run");
  }
  const auto switches_now = [&] {
    std::map<std::string, double> t;
    for (auto& n : procs.nodes()) {
      if (const auto c = process_context_switches(n->process.pid())) t[n->name] = c->voluntary;
    }
    return t;
  };
  const auto start_cpu = cpu_now();
  const auto start_switches = switches_now();
  const auto start = Clock::now();
  std::optional<Clock::time_point> end;
  std::map<std::string, double> end_cpu, end_switches;
  procs.pump_until(
      [&] {
        watch.take();
        if (!end && watch.has("plant", ntvarm_msg_NODE_FINISHED)) {
          end = Clock::now();
          end_cpu = cpu_now();
          end_switches = switches_now();
          // The plant is already ending when it says FINISHED: its counters are those of its exit dump.
          if (callgrind) {
            for (auto& n : procs.nodes())
              if (n->name != "plant")
                callgrind_control("-d", n->process.pid(), dir + "/logs/callgrind_control.log",
                                  [&] { return n->process.poll_exit().has_value(); });
          }
        }
        return plant.exit.has_value();
      },
      std::chrono::duration<double>(static_cast<double>(steps) * (callgrind ? 0.5 : 0.05) + 120));
  if (!plant.exit || !plant.exit->success() || !end) fail("the plant did not finish its run");
  procs.pump_until(
      [&] {
        for (const char* name : {"controller", "estimator"}) {
          if (!procs.node(name).exit) return false;
        }
        return true;
      },
      std::chrono::seconds(callgrind ? 120 : 10));
  for (const char* name : {"controller", "estimator", "wire", "recorder"}) {
    NodeProcesses::Node& n = procs.node(name);
    if (n.exit) continue;
    n.process.send(SIGINT);
    procs.pump_until([&] { return n.exit.has_value(); }, std::chrono::seconds(callgrind ? 120 : 10));
  }
  procs.stop_all(std::chrono::seconds(5));
  for (auto& n : procs.nodes()) {
    if (!n->exit || !n->exit->success()) fail("node '" + n->name + "' did not end cleanly");
  }

  RunResult r;
  r.plant = launch::read_json_file(files.path("plant_summary.json"));
  r.steps = r.plant.at("steps").get<std::uint64_t>();
  const double window = std::chrono::duration<double>(*end - start).count();
  r.steps_per_s = static_cast<double>(r.steps) / window;
  for (const auto& [name, t] : end_cpu) {
    if (start_cpu.count(name)) r.cpu_us_per_step[name] = (t - start_cpu.at(name)) * 1e6 / r.steps;
  }
  for (const auto& [name, n] : end_switches) {
    if (start_switches.count(name))
      r.voluntary_switches_per_step[name] = (n - start_switches.at(name)) / static_cast<double>(r.steps);
  }
  if (callgrind) {
    // The dump made at FINISHED is the file's first part ("<file>.1"); the one at the exit ("<file>") is the
    // rest, and for the plant, or a node that ended before it was dumped, all of it (its run's end and its
    // exit: DDS's teardown, the summary).
    for (auto& n : procs.nodes()) {
      const std::string whole = files.path("callgrind." + n->name);
      const bool at_exit = n->name == "plant" || !fs::exists(whole + ".1");
      const std::string part = at_exit ? whole : whole + ".1";
      if (at_exit && n->name != "plant") r.instructions_include_exit.push_back(n->name);
      r.instructions_per_step[n->name] = callgrind_total(part) / static_cast<double>(r.steps);
    }
  }
  std::map<std::string, json> summaries;
  for (const launch::NodeSpec& n : specs) {
    if (n.role != launch::NodeRole::recorder)
      summaries[n.name] = launch::read_json_file(files.path(n.name + "_summary.json"));
  }
  r.delivery =
      launch::delivery_report(summaries, launch::read_json_file(files.path("recorder_summary.json")));
  r.plant_csv = files.path("plant.csv");
  return r;
}

bool same_file(const std::string& a, const std::string& b) {
  std::ifstream x(a, std::ios::binary), y(b, std::ios::binary);
  const std::string sx((std::istreambuf_iterator<char>(x)), {}), sy((std::istreambuf_iterator<char>(y)), {});
  return x && y && !sx.empty() && sx == sy;
}

std::optional<int> nice_of(const FullLockstepOptions& o, const std::string& label) {
  const auto it = o.build_nice.find(label);
  return it == o.build_nice.end() ? std::nullopt : std::optional<int>(it->second);
}

std::vector<int> cpus_of(const FullLockstepOptions& o, const std::string& label) {
  const auto it = o.build_cpus.find(label);
  return it == o.build_cpus.end() ? std::vector<int>{} : it->second;
}

}  // namespace

json run_full_lockstep(const FullLockstepOptions& o) {
  const std::size_t builds = o.builds.size();
  std::vector<std::vector<RunResult>> runs(builds);
  // A B B A ...: every build runs first as often as last.
  for (int rep = 0; rep < o.reps; ++rep) {
    for (std::size_t i = 0; i < builds; ++i) {
      const std::size_t b = rep % 2 == 0 ? i : builds - 1 - i;
      const auto& [label, bin] = o.builds[b];
      runs[b].push_back(run_once(o, bin, cpus_of(o, label), nice_of(o, label),
                                 o.dir + "/" + label + "_" + std::to_string(rep), false));
    }
  }
  json out{{"steps_per_run", o.steps}, {"repetitions", o.reps}, {"builds", json::object()}};
  for (std::size_t b = 0; b < builds; ++b) {
    const auto& [label, bin] = o.builds[b];
    json per_run = json::array();
    std::vector<double> rates;
    std::map<std::string, std::vector<double>> cpu, switches;
    bool delivered = true;
    for (const RunResult& r : runs[b]) {
      rates.push_back(r.steps_per_s);
      json c = json::object();
      for (const auto& [name, us] : r.cpu_us_per_step) {
        cpu[name].push_back(us);
        c[name] = round_to(us, 0.1);
      }
      json w = json::object();
      for (const auto& [name, n] : r.voluntary_switches_per_step) {
        switches[name].push_back(n);
        w[name] = round_to(n, 0.01);
      }
      delivered = delivered && r.delivery.value("complete", false);
      per_run.push_back({{"steps_per_s", round_to(r.steps_per_s, 0.1)},
                         {"cpu_us_per_step", c},
                         {"voluntary_switches_per_step", w},
                         {"missed_periods", r.plant.value("missed_periods", -1)},
                         {"delivery_complete", r.delivery.value("complete", false)}});
    }
    json cpu_median = json::object();
    double cpu_total = 0.0;
    for (const auto& [name, v] : cpu) {
      cpu_median[name] = round_to(median(v), 0.1);
      cpu_total += median(v);
    }
    json switches_median = json::object();
    for (const auto& [name, v] : switches) switches_median[name] = round_to(median(v), 0.01);
    out["builds"][label] = {
        {"bin_dir", bin},
        {"cpus", cpus_of(o, label)},
        {"background_nice", nice_of(o, label) ? json(*nice_of(o, label)) : json("default")},
        {"steps_per_s_median", round_to(median(rates), 0.1)},
        {"cpu_us_per_step_median", cpu_median},
        {"cpu_us_per_step_total", round_to(cpu_total, 0.1)},
        {"voluntary_switches_per_step_median", switches_median},
        {"recorded_equals_published", delivered},
        {"runs", per_run}};
  }
  // Lockstep is a function of the scenario: every run of every build writes the same plant.csv.
  bool identical = true;
  for (std::size_t b = 0; b < builds; ++b) {
    for (const RunResult& r : runs[b]) identical = identical && same_file(runs[0][0].plant_csv, r.plant_csv);
  }
  out["plant_csv_identical"] = identical;
  if (builds >= 2) {
    // Ratio of the last build to the first, per repetition (runs a few seconds apart) and their median.
    std::vector<double> ratios;
    for (int rep = 0; rep < o.reps; ++rep) {
      ratios.push_back(runs[builds - 1][rep].steps_per_s / runs[0][rep].steps_per_s);
    }
    out["rate_ratio_last_to_first"] = {{"median", round_to(median(ratios), 0.001)},
                                       {"by_repetition", ratios}};
  }
  if (o.callgrind) {
    json cg = json::object();
    for (std::size_t b = 0; b < builds; ++b) {
      const auto& [label, bin] = o.builds[b];
      const RunResult r =
          run_once(o, bin, cpus_of(o, label), nice_of(o, label), o.dir + "/" + label + "_callgrind", true);
      json per_node = json::object();
      double total = 0.0;
      for (const auto& [name, n] : r.instructions_per_step) {
        per_node[name] = std::round(n);
        total += n;
      }
      cg[label] = {{"steps", r.steps},
                   {"instructions_per_step", per_node},
                   {"instructions_per_step_total", std::round(total)},
                   // These nodes ended before their dump at FINISHED: their count includes their exit.
                   {"instructions_include_exit", r.instructions_include_exit},
                   {"missed_periods", r.plant.value("missed_periods", -1)},
                   {"recorded_equals_published", r.delivery.value("complete", false)}};
    }
    out["callgrind"] = cg;
  }
  return out;
}

}  // namespace ntvarm::bench
