// bench_loop --full: the full node set of a scenario in realtime mode at 1 kHz. The node set and its command
// lines come from the launcher library (parse_scenario, node_set); this file adds what the launcher does not
// do: real-time scheduling and CPU placement of each node, CPU accounting, and a stall monitor.
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "bench_runs.hpp"
#include "cpu_times.hpp"
#include "full_loop_sections.hpp"
#include "node_processes.hpp"
#include "ntvarm/launch/delivery.hpp"
#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/node_set.hpp"
#include "ntvarm/launch/placement.hpp"
#include "ntvarm/launch/scenario.hpp"
#include "stall_monitor.hpp"

namespace ntvarm::bench {
namespace {

constexpr double kPeriodS = 0.001;  // 1 kHz

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The loop of full_loop_sections() at 1 kHz (the estimator at 100 Hz), with the wire between the plant and
// the rest, unimpaired unless asked.
std::string scenario_text(const FullNodeSetOptions& o) {
  std::string wire = "wire: {}\n";
  if (!o.impair.empty()) {
    wire =
        "wire:\n  relays:\n"
        "    - {topic: ntvarm/joint_state, direction: state, impair: \"" +
        o.impair +
        "\"}\n"
        "    - {topic: ntvarm/joint_command, direction: command}\n";
  }
  return "name: bench_full\n"
         "robot: thesis2link\n"
         "dt: " +
         std::to_string(kPeriodS) +
         "\n"
         "duration: " +
         std::to_string(o.seconds) +
         "\n"
         "mode: realtime\n"
         "scheduling: {priority: " +
         std::to_string(o.rt_priority) + ", placement: " + o.plan +
         "}\n"
         "seed: 1\n" +
         full_loop_sections() + (o.viz ? "viz: {port: 0}\n" : "") + wire;
}

struct Snapshot {
  Clock::time_point when;
  std::uint64_t realtime = 0;
  std::map<std::string, double> process_cpu_s;
  std::vector<CpuTimes> cpus;
};

Snapshot snapshot(NodeProcesses& procs) {
  Snapshot s;
  s.when = Clock::now();
  s.realtime = realtime_ns();
  for (auto& n : procs.nodes()) {
    if (const auto t = process_cpu_s(n->process.pid())) s.process_cpu_s[n->name] = *t;
  }
  s.cpus = cpu_times();
  return s;
}

double round_to(double v, double unit) { return std::round(v / unit) * unit; }

// The port viz_node bound, from its log line "viz_node: serving ws://HOST:PORT ...".
std::string viz_port(const std::string& log) {
  std::ifstream in(log);
  const std::string key = "serving ws://";
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(key);
    if (at == std::string::npos) continue;
    const auto colon = line.find(':', at + key.size());
    const auto end = line.find_first_not_of("0123456789", colon + 1);
    return line.substr(colon + 1, end - colon - 1);
  }
  throw std::runtime_error("no port in " + log);
}

// Per CPU: how many stalls the monitor saw in [from, to] (CLOCK_REALTIME ns), and the rate per minute.
json stalls_by_cpu(const StallMonitor& monitor, std::uint64_t from, std::uint64_t to) {
  std::map<int, std::vector<double>> by_cpu;
  for (const StallMonitor::Stall& s : monitor.between(from, to)) {
    by_cpu[s.cpu].push_back(static_cast<double>(s.end_ns - s.start_ns) * 1e-6);
  }
  const double minutes = static_cast<double>(to - from) * 1e-9 / 60.0;
  json per_cpu = json::object();
  for (auto& [cpu, ms] : by_cpu) {
    std::sort(ms.begin(), ms.end());
    double total = 0.0;
    for (double m : ms) total += m;
    const std::size_t over_10 =
        static_cast<std::size_t>(ms.end() - std::lower_bound(ms.begin(), ms.end(), 10.0));
    per_cpu[std::to_string(cpu)] = {{"count", ms.size()},
                                    {"per_minute", round_to(static_cast<double>(ms.size()) / minutes, 0.1)},
                                    {"over_10ms", over_10},
                                    {"total_ms", round_to(total, 0.01)},
                                    {"max_ms", round_to(ms.back(), 0.01)}};
  }
  return per_cpu;
}

// Per CPU: the slowdowns the monitor's probe saw in [from, to], the rate per minute and the worst factor.
json slowdowns_by_cpu(const StallMonitor& monitor, std::uint64_t from, std::uint64_t to) {
  std::map<int, std::pair<std::size_t, double>> by_cpu;  // count, worst factor
  for (const StallMonitor::Slowdown& s : monitor.slowdowns_between(from, to)) {
    auto& [count, worst] = by_cpu[s.cpu];
    ++count;
    worst = std::max(worst, s.factor);
  }
  const double minutes = static_cast<double>(to - from) * 1e-9 / 60.0;
  json per_cpu = json::object();
  for (const auto& [cpu, c] : by_cpu) {
    per_cpu[std::to_string(cpu)] = {{"count", c.first},
                                    {"per_minute", round_to(static_cast<double>(c.first) / minutes, 0.1)},
                                    {"max_factor", round_to(c.second, 0.1)}};
  }
  return per_cpu;
}

}  // namespace

json run_full_node_set(const FullNodeSetOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.dir);
  const launch::Scenario scenario =
      launch::parse_scenario(YAML::Load(scenario_text(o)), "<bench_loop --full>", o.dir);
  // No run id: the nodes use the default partition (viz_node finds their run by their NodeStatus).
  const launch::RunFiles files{fs::absolute(o.dir).string(), {}};
  const std::vector<int> run_cpus = launch::usable_cpus();
  launch::write_node_files(scenario, files, run_cpus);
  const std::vector<launch::NodeSpec> specs =
      launch::node_set(scenario, files, o.bin_dir, o.domain, run_cpus);
  const auto plan = launch::realtime_placement(o.plan, o.rt_priority, run_cpus);  // as node_set placed them
  json placement = json::object();
  for (const launch::NodeSpec& n : specs) {
    // The viewer is placed where the recorder is (node_set does the same).
    const launch::Placement& p =
        plan.at(n.role == launch::NodeRole::viz ? launch::NodeRole::recorder : n.role);
    placement[n.name] = {{"fifo_priority", p.priority},
                         {"state_write_priority", p.state_write_priority},
                         {"cpu", p.own_cpu >= 0          ? json(std::vector<int>{p.own_cpu})
                                 : !p.start_cpus.empty() ? json(p.start_cpus)
                                                         : json("any")}};
  }

  // Made before any node starts (it pins one thread to every CPU this process may use).
  std::unique_ptr<StallMonitor> monitor;
  if (o.stall_monitor) {
    monitor = std::make_unique<StallMonitor>(
        std::chrono::nanoseconds(static_cast<std::int64_t>(o.stall_threshold_ms * 1e6)),
        std::chrono::nanoseconds(static_cast<std::int64_t>(o.stall_period_ms * 1e6)));
  }
  // The machine's own stalls, with no node running: what the run's stalls and misses compare with.
  std::optional<json> baseline;
  if (monitor && o.stall_baseline_s > 0.0) {
    const std::uint64_t from = realtime_ns();
    std::this_thread::sleep_for(std::chrono::duration<double>(o.stall_baseline_s));
    const std::uint64_t to = realtime_ns();
    baseline = json{{"seconds", o.stall_baseline_s},
                    {"by_cpu", stalls_by_cpu(*monitor, from, to)},
                    {"slowdowns_by_cpu", slowdowns_by_cpu(*monitor, from, to)}};
  }
  NodeStatusWatch watch(o.domain);
  NodeProcesses procs(o.dir);
  const auto fail = [&](const std::string& what) {
    procs.stop_all(std::chrono::seconds(5));
    throw std::runtime_error("bench_loop --full: " + what + "; see " + o.dir + "/logs");
  };
  const auto ended_early = [&]() -> std::string {
    for (auto& n : procs.nodes()) {
      if (n->exit) return "node '" + n->name + "' ended early (" + n->exit->describe() + ")";
    }
    return "";
  };
  // As the launcher does (see launch/launcher.hpp): every node but the plant at once, the plant once each of
  // them is ready (a node's READY waits for the peers it needs, some of which start after it).
  std::vector<const launch::NodeSpec*> started;
  for (const launch::NodeSpec& spec : specs) {
    if (spec.role == launch::NodeRole::plant) {
      for (const launch::NodeSpec* s : started) {
        NodeProcesses::Node& node = procs.node(s->name);
        const bool by_status = s->role != launch::NodeRole::viz;
        const bool ready = procs.pump_until(
            [&] {
              watch.take();
              return (by_status ? watch.ready(s->name) : node.lines > 0) || node.exit.has_value();
            },
            std::chrono::seconds(30));
        if (!ready) fail("node '" + s->name + "' was not ready after 30 s");
        if (const std::string e = ended_early(); !e.empty()) fail(e);
      }
      procs.start(spec.name, spec.program, spec.args, spec.start_cpus, spec.nice);
      break;
    }
    NodeProcesses::Node& node = procs.start(spec.name, spec.program, spec.args, spec.start_cpus, spec.nice);
    started.push_back(&spec);
    if (spec.role == launch::NodeRole::viz) {
      if (!procs.pump_until([&] { return node.lines > 0 || node.exit.has_value(); },
                            std::chrono::seconds(30)))
        fail("node '" + spec.name + "' printed nothing in 30 s");
      const std::string url = "ws://127.0.0.1:" + viz_port(o.dir + "/logs/viz.log") + "/";
      NodeProcesses::Node& client =
          procs.start("viz_client", o.node_program, {o.viz_client_script, o.js_dir, url}, spec.start_cpus);
      if (!procs.pump_until([&] { return client.lines > 0 || client.exit.has_value(); },
                            std::chrono::seconds(30)) ||
          client.exit)
        fail("the viewer's client did not subscribe");
    }
  }
  NodeProcesses::Node& plant = procs.node("plant");
  if (!procs.pump_until(
          [&] {
            watch.take();
            return watch.has("plant", ntvarm_msg_NODE_RUNNING) || plant.exit.has_value();
          },
          std::chrono::seconds(60)) ||
      plant.exit) {
    fail("the plant did not start its run");
  }
  const Snapshot start = snapshot(procs);
  std::optional<Snapshot> end;
  // The end is taken when the plant says FINISHED, before it exits and its CPU time is gone with it.
  procs.pump_until(
      [&] {
        watch.take();
        if (!end && watch.has("plant", ntvarm_msg_NODE_FINISHED)) end = snapshot(procs);
        return plant.exit.has_value();
      },
      std::chrono::duration<double>(o.seconds * 3 + 60));
  if (!plant.exit) fail("the plant did not finish");
  if (!plant.exit->success()) fail("the plant failed (" + plant.exit->describe() + ")");
  if (!end) end = snapshot(procs);
  // Controller and estimator stop by themselves at the duration; then the wire and, last, the recorder.
  procs.pump_until(
      [&] {
        for (const char* name : {"controller", "estimator"}) {
          if (!procs.node(name).exit) return false;
        }
        return true;
      },
      std::chrono::seconds(10));
  for (const char* name : {"controller", "estimator", "wire", "recorder", "viz_client", "viz"}) {
    const bool present = std::any_of(procs.nodes().begin(), procs.nodes().end(),
                                     [&](const auto& n) { return n->name == name; });
    if (!present) continue;
    NodeProcesses::Node& n = procs.node(name);
    if (n.exit) continue;
    n.process.send(SIGINT);
    procs.pump_until([&] { return n.exit.has_value(); }, std::chrono::seconds(10));
  }
  procs.stop_all(std::chrono::seconds(2));
  if (monitor) monitor->stop();

  const double window = std::chrono::duration<double>(end->when - start.when).count();
  json cpu_share = json::object(), exits = json::object();
  double total_share = 0.0;
  for (auto& n : procs.nodes()) {
    exits[n->name] = n->exit ? n->exit->describe() : "running";
    const auto a = start.process_cpu_s.find(n->name);
    const auto b = end->process_cpu_s.find(n->name);
    if (a == start.process_cpu_s.end() || b == end->process_cpu_s.end()) {
      cpu_share[n->name] = nullptr;
      continue;
    }
    const double share = (b->second - a->second) / window;
    total_share += share;
    cpu_share[n->name] = round_to(share, 1e-4);
  }
  json cpus = json::array();
  for (const CpuTimes& b : end->cpus) {
    for (const CpuTimes& a : start.cpus) {
      if (a.cpu != b.cpu) continue;
      cpus.push_back({{"cpu", b.cpu},
                      {"busy", round_to((b.busy - a.busy) / window, 1e-4)},
                      {"idle", round_to((b.idle - a.idle) / window, 1e-4)},
                      {"steal", round_to((b.steal - a.steal) / window, 1e-4)}});
    }
  }
  json stalls = json::object();
  if (monitor) {
    stalls = {{"threshold_ms", o.stall_threshold_ms},
              {"period_ms", o.stall_period_ms},
              {"monitor_at_fifo_99", monitor->realtime()},
              {"by_cpu", stalls_by_cpu(*monitor, start.realtime, end->realtime)},
              {"slowdowns_by_cpu", slowdowns_by_cpu(*monitor, start.realtime, end->realtime)}};
    if (baseline) stalls["baseline"] = *baseline;
  }
  // Every node writes <name>_summary.json at its end (null when it wrote none).
  std::map<std::string, json> summaries;
  for (const launch::NodeSpec& n : specs) {
    if (n.role != launch::NodeRole::recorder)
      summaries[n.name] = launch::read_json_file(files.path(n.name + "_summary.json"));
  }
  const json plant_summary = summaries["plant"], controller = summaries["controller"],
             estimator = summaries["estimator"], wire = summaries["wire"];
  json out{{"nodes", placement},
           {"plan", o.plan},
           {"wire_impairment", o.impair.empty() ? "none" : o.impair},
           {"seconds", o.seconds},
           {"window_s", round_to(window, 1e-3)},
           {"cpu_share", cpu_share},
           {"cpu_share_total", round_to(total_share, 1e-4)},
           {"cpus", cpus},
           {"stalls", stalls},
           {"exits", exits}};
  if (monitor && !plant_summary.is_null()) {
    // The plant's misses whose window overlaps a stall of the machine (any CPU: a stalled CPU holds up
    // whatever it was about to run, and a copy bound for it holds up its sender), and of those, how many
    // overlap a stall of the plant's own CPU (null when it is not bound to one). A deadline miss is
    // `explained` when the plant's CPU was stalled for so much of its window (from when the state was due
    // to when it went out) that, without the stalls, the state would have been less than a period late.
    // `in_stalls_or_slowdowns`: overlapping a stall of any CPU or a slowdown of the plant's CPU.
    const int plant_cpu = plan.at(launch::NodeRole::plant).own_cpu;
    const auto period_ns = static_cast<std::uint64_t>(kPeriodS * 1e9);
    struct Attributed {
      const char* list;
      const char* key;
      bool explain;  // a missed period's window is a period long by construction: nothing to explain
    };
    for (const Attributed& kind : {Attributed{"deadline_miss_windows", "deadline_misses_in_stalls", true},
                                   Attributed{"missed_period_windows", "missed_periods_in_stalls", false}}) {
      std::size_t listed = 0, in_stalls = 0, on_plant_cpu = 0, explained = 0, in_stalls_or_slowdowns = 0;
      for (const json& w : plant_summary.value(kind.list, json::array())) {
        ++listed;
        const auto from = w.at(1).get<std::int64_t>(), to = w.at(2).get<std::int64_t>();
        if (from <= 0 || to < from) continue;
        const auto a = static_cast<std::uint64_t>(from), b = static_cast<std::uint64_t>(to);
        const std::vector<StallMonitor::Stall> overlapping = monitor->between(a, b);
        if (!overlapping.empty()) ++in_stalls;
        std::uint64_t stalled_ns = 0;
        bool on_plant = false;
        for (const StallMonitor::Stall& st : overlapping) {
          if (st.cpu != plant_cpu) continue;
          on_plant = true;
          stalled_ns += std::min(st.end_ns, b) - std::max(st.start_ns, a);
        }
        if (on_plant) ++on_plant_cpu;
        if (on_plant && (b - a) - stalled_ns < period_ns) ++explained;
        const std::vector<StallMonitor::Slowdown> slow = monitor->slowdowns_between(a, b);
        if (!overlapping.empty() ||
            std::any_of(slow.begin(), slow.end(),
                        [&](const StallMonitor::Slowdown& sd) { return sd.cpu == plant_cpu; }))
          ++in_stalls_or_slowdowns;
      }
      const auto for_plant_cpu = [&](std::size_t n) { return plant_cpu >= 0 ? json(n) : json(nullptr); };
      json& counts = out[kind.key];
      counts = {{"listed", listed},
                {"in_stalls", in_stalls},
                {"on_plant_cpu", for_plant_cpu(on_plant_cpu)},
                {"in_stalls_or_slowdowns", in_stalls_or_slowdowns}};
      if (kind.explain) counts["explained"] = for_plant_cpu(explained);
    }
  }
  if (!plant_summary.is_null()) {
    for (const char* key : {"steps", "commands_applied", "deadline_misses", "missed_periods", "late_commands",
                            "hold_engagements", "latency_p50_us", "latency_p99_us", "latency_max_us",
                            "state_lateness_p50_us", "state_lateness_p99_us", "state_lateness_max_us",
                            "fifo_priority", "memory_locked", "cpu", "rejected"}) {
      if (plant_summary.contains(key)) out[key] = plant_summary[key];
    }
  }
  if (!controller.is_null()) {
    out["controller"] = {{"commands", controller.value("commands", json(nullptr))},
                         {"shadow_commands", controller.value("shadow_commands", json(nullptr))},
                         {"estimates", controller.value("estimates", json(nullptr))},
                         {"failed_writes", controller.value("failed_writes", json(nullptr))}};
  }
  if (!estimator.is_null()) out["estimator"] = estimator;
  if (!wire.is_null()) out["wire"] = wire;
  if (o.viz) {
    const json viz = summaries["viz"];
    out["viz"] = viz.is_null() ? json(nullptr)
                               : json{{"bridge", viz["bridge"]},
                                      {"samples", viz["samples"]},
                                      {"overload_drops", viz["overload_drops"]}};
    const std::string last = procs.node("viz_client").last_json;
    out["viz_client"] = last.empty() ? json(nullptr) : json::parse(last, nullptr, false);
  }
  // Whether the recorder got every sample of the reliable keep-all topics: a placement that starves it (or
  // a transport change that delays its discovery) shows here, not in the latency.
  const json delivery =
      launch::delivery_report(summaries, launch::read_json_file(files.path("recorder_summary.json")));
  out["delivery"] = {{"complete", delivery["complete"]},
                     {"judged_topics", delivery["judged_topics"]},
                     {"lost", delivery["lost"]},
                     {"extra", delivery["extra"]}};
  if (fs::exists(files.path("recording.mcap")))
    out["recording_bytes"] = fs::file_size(files.path("recording.mcap"));
  return out;
}

}  // namespace ntvarm::bench
