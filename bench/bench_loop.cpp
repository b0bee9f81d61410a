// Closed-loop rate of the distributed simulation against raw Cyclone DDS ping-pong, measured in one run:
//   build/bin/bench_loop [--steps N] [--rounds R] [--realtime-seconds S] [--rt-priority P] [--realtime-cpu C]
//                        [--full [--plan P] [--impair SETTINGS] [--viz [--viz-rounds R] [--viz-attack]]]
//                        [--robots N]
//                        [--skip-lockstep] [--full-lockstep [--build LABEL=BIN_DIR ...] [--full-steps N]
//                        [--full-reps R] [--callgrind [--callgrind-steps N]]]
//                        [--skip-realtime]
// prints JSON: loop_steps_per_s (lockstep plant_node + a trivial controller process),
// pingpong_roundtrips_per_s (two processes exchanging a JointState and a JointCommand of the same size and
// content), ratio, and for the realtime mode at 1 kHz: deadline_misses, latency_p50_us, latency_p99_us (state
// published -> command received by the plant), state_lateness_* (state published after its slot on the
// schedule).
//
// The ping-pong is the loop with both nodes' work taken out, so that the ratio is what the plant and the
// controller cost per step: the same message types filled the same way (so the same serialized sizes), the
// same QoS (reliable, keep-all), two processes, and on each side a waitset on the reader's unread-data
// condition and takes in the same batches. The machine is shared (other jobs compile on its two cores), so
// the two measurements are interleaved A B B A ... over `rounds` rounds and each figure is the total count
// over the total time of its rounds; the per-round figures and the load average are reported beside them.
// Lockstep and ping-pong run in the default scheduling class on any CPU (`chrt -f 20 bench_loop` runs both at
// SCHED_FIFO instead, which shields them alike from a busy machine); the realtime run puts plant and
// controller at SCHED_FIFO --rt-priority, both bound to --realtime-cpu (default: the last CPU; -1: any).
//
// --full: the realtime run is the full node set instead (plant, wire, controller with two shadows, estimator
// at 100 Hz, recorder; see bench_runs.hpp for --plan, the CPU placement), with each node's CPU share and the
// machine's stalls (--stall-baseline-s S: first S s of the stall monitor alone, the machine's own rate), and
// how many of the plant's deadline misses a stall explains. --viz: the full node set alternately without and
// with the live view (viz_node plus one client subscribed to every channel), A B B A ... over --viz-rounds
// pairs, and the p50 state->command latency of each side (median of its runs) and their ratio; with
// --viz-attack the viewer is attacked meanwhile (bench/viz_attacker.mjs) beside its one client. --robots N:
// also N arms in one domain in lockstep (aggregate steps/s, cross-talk checks). --full-lockstep: the full
// node set in lockstep, of this build or of each --build (interleaved A B B A ...), steps/s and each node's
// CPU time per step, and with --callgrind each node's instructions per step (see full_lockstep.cpp).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "../tests/support/child_process.hpp"
#include "../tests/support/matched_endpoints.hpp"
#include "bench_runs.hpp"
#include "ntvarm/transport/transport.hpp"

namespace tp = ntvarm::transport;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kTakeBatch = 8;  // as plant_node and pd_peer take
constexpr Eigen::Index kJoints = 2;    // thesis2link, the loop's robot

std::string bin_dir(const char* argv0) { return std::filesystem::path(argv0).parent_path().string(); }

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

// The state ("on", "off") of each DAMON monitor of the kernel (none: no DAMON). On the testbed VM, DAMON's
// proactive reclaim samples memory every 0.5 s, and while it runs the loop's CPU runs several times slower
// for about a millisecond (see README, Under load): a run's deadline misses depend on it.
json damon_states() {
  json states = json::array();
  const std::filesystem::path root("/sys/kernel/mm/damon/admin/kdamonds");
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(root, error)) {
    std::ifstream in(entry.path() / "state");
    std::string state;
    if (in >> state) states.push_back(state);
  }
  return states;
}

json run_loop(const std::string& bin, unsigned domain, const std::string& mode, double duration,
              const std::string& dir, int rt_priority, int cpu, const std::string& tag) {
  const std::string summary = dir + "/plant_" + tag + ".json";
  // Each waits for the other by name, as the launcher's nodes do.
  std::vector<std::string> plant_args{"--domain",
                                      std::to_string(domain),
                                      "--mode",
                                      mode,
                                      "--duration",
                                      std::to_string(duration),
                                      "--summary",
                                      summary,
                                      "--peers",
                                      "pd_peer",
                                      "--state-readers",
                                      "pd_peer",
                                      "--command-writers",
                                      "pd_peer",
                                      "--log-level",
                                      "warn"};
  std::vector<std::string> peer_args{"--domain", std::to_string(domain), "--command-readers", "plant",
                                     mode == "lockstep" ? "--trivial" : "--kp=0"};
  if (mode == "realtime") {
    plant_args.insert(plant_args.end(), {"--realtime-priority", std::to_string(rt_priority), "--realtime-cpu",
                                         std::to_string(cpu)});
    peer_args.insert(peer_args.end(),
                     {"--rt-priority", std::to_string(rt_priority), "--cpu", std::to_string(cpu)});
  }
  ntvarm::testing::ChildProcess plant(bin + "/plant_node", plant_args, dir + "/plant_" + tag + ".out");
  ntvarm::testing::ChildProcess peer(bin + "/ntvarm_pd_peer", peer_args, dir + "/peer_" + tag + ".out");
  if (plant.wait_for(std::chrono::seconds(static_cast<int>(duration * 10 + 120))) != 0) {
    throw std::runtime_error("plant_node failed in " + mode + " mode; see " + dir);
  }
  peer.kill(SIGTERM);
  peer.wait_for(std::chrono::seconds(5));
  return json::parse(ntvarm::testing::read_file(summary));
}

// The controller's side: answers every JointState with a JointCommand filled as pd_peer --trivial fills it.
int pong(unsigned domain, std::uint64_t count) {
  tp::Participant p(domain, tp::loopback_config());
  tp::Topic<ntvarm::msg::JointState> ping_topic(p, "bench/ping");
  tp::Topic<ntvarm::msg::JointCommand> pong_topic(p, "bench/pong");
  tp::Reader<ntvarm::msg::JointState> in(p, ping_topic, tp::QosProfile::keep_all());
  tp::Writer<ntvarm::msg::JointCommand> out(p, pong_topic, tp::QosProfile::keep_all());
  tp::WaitSet ws(p);
  ws.attach(in, 1);
  tp::Sample<ntvarm::msg::JointCommand> reply;
  tp::assign_string(reply->source, "pd_peer", "source");
  tp::assign_string(reply->controller, "zero", "controller");
  reply->source_wall_time_ns = 1;
  tp::assign_joints(reply->tau, Eigen::VectorXd::Zero(kJoints), "tau");
  std::uint64_t answered = 0;
  const auto answer = [&](const ntvarm::msg::JointState& s, const tp::SampleInfo&) {
    reply->robot_id = s.robot_id;
    reply->step = s.step;
    reply->sequence_number = answered++;
    out.write(reply);
  };
  const auto give_up = Clock::now() + std::chrono::seconds(120);
  while (answered < count && Clock::now() < give_up) {
    ws.wait(std::chrono::milliseconds(100));
    while (in.take_each(answer, kTakeBatch) == kTakeBatch) {
    }
  }
  out.wait_for_acknowledgments(std::chrono::seconds(2));
  return answered == count ? 0 : 1;
}

// The plant's side: publishes a JointState filled as plant_node fills it and waits for the answer.
double ping(const std::string& bin, unsigned domain, std::uint64_t count, const std::string& dir,
            const std::string& tag) {
  ntvarm::testing::ChildProcess peer(
      bin + "/bench_loop", {"--pong-domain", std::to_string(domain), "--steps", std::to_string(count)},
      dir + "/pong_" + tag + ".out");
  double rate = 0.0;
  {
    tp::Participant p(domain, tp::loopback_config());
    tp::Topic<ntvarm::msg::JointState> ping_topic(p, "bench/ping");
    tp::Topic<ntvarm::msg::JointCommand> pong_topic(p, "bench/pong");
    tp::Writer<ntvarm::msg::JointState> out(p, ping_topic, tp::QosProfile::keep_all());
    tp::Reader<ntvarm::msg::JointCommand> in(p, pong_topic, tp::QosProfile::keep_all());
    tp::WaitSet ws(p);
    ws.attach(in, 1);
    if (!ntvarm::testing::wait_for_matched_readers(out, 1, std::chrono::seconds(30)) ||
        !ntvarm::testing::wait_for_matched_writers(in, 1, std::chrono::seconds(30))) {
      throw std::runtime_error("ping-pong peers did not discover each other");
    }
    // The pong process's writer matches this reader on its own side, which this side cannot see: a pause
    // keeps the first answers from being lost (a transport bench of two private processes, not a node).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    tp::Sample<ntvarm::msg::JointState> s;
    for (auto* seq : {&s->q, &s->qd, &s->q_true, &s->qd_true}) {
      tp::assign_joints(*seq, Eigen::VectorXd::Zero(kJoints), "state");
    }
    std::uint64_t answers = 0;
    const auto start = Clock::now();
    for (std::uint64_t k = 0; k < count; ++k) {
      s->step = k;
      s->sim_time = static_cast<double>(k) * 1e-3;
      s->source_wall_time_ns = std::chrono::system_clock::now().time_since_epoch().count();
      out.write(s);
      const std::uint64_t before = answers;
      while (answers == before) {
        if (ws.wait(std::chrono::seconds(5)).empty())
          throw std::runtime_error("ping-pong: no answer for 5 s");
        while (in.take_each([&](const ntvarm::msg::JointCommand&, const tp::SampleInfo&) { ++answers; },
                            kTakeBatch) == kTakeBatch) {
        }
      }
    }
    rate = static_cast<double>(count) / std::chrono::duration<double>(Clock::now() - start).count();
  }
  if (peer.wait_for(std::chrono::seconds(10)) != 0) throw std::runtime_error("the pong process failed");
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_loop: closed-loop steps/s vs raw DDS ping-pong, and realtime deadline/latency figures"};
  std::uint64_t steps = 20000;
  // Realtime: plant and controller at SCHED_FIFO on one CPU (the last), so each hand-over between them is a
  // wake-up on the CPU that is already running, not an inter-processor wake-up of another (idle) one.
  int rounds = 4, rt_priority = 70, rt_cpu = static_cast<int>(std::thread::hardware_concurrency()) - 1;
  double realtime_seconds = 60.0;
  bool skip_realtime = false, skip_lockstep = false, full = false;
  unsigned pong_domain = 0;
  app.add_option("--steps", steps, "lockstep steps (and ping-pong round trips) per round")
      ->capture_default_str();
  app.add_option("--rounds", rounds, "interleaved rounds of ping-pong and loop")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--realtime-seconds", realtime_seconds, "realtime run length at 1 kHz")
      ->capture_default_str();
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of plant and peer in realtime (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option("--realtime-cpu", rt_cpu, "bind plant and peer to this CPU in realtime (-1: any)")
      ->capture_default_str();
  app.add_flag("--skip-realtime", skip_realtime, "only the lockstep and ping-pong figures");
  app.add_flag("--skip-lockstep", skip_lockstep, "only the realtime figures");
  app.add_flag("--full", full, "realtime with the full node set instead of plant + trivial peer");
  ntvarm::bench::FullNodeSetOptions full_options;
  app.add_option("--plan", full_options.plan,
                 "--full: CPU placement: one_cpu, shared, split, fifo_any or none")
      ->capture_default_str();
  app.add_option("--impair", full_options.impair, "--full: wire impairment of the state (default: none)");
  bool no_stall_monitor = false;
  app.add_flag("--no-stall-monitor", no_stall_monitor,
               "--full: no SCHED_FIFO 99 stall-timing thread per CPU");
  app.add_option("--stall-threshold-ms", full_options.stall_threshold_ms,
                 "--full: a CPU that runs the monitor this late has stalled")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--stall-period-ms", full_options.stall_period_ms,
                 "--full: how often the monitor wakes (it sees every stall longer than this)")
      ->check(CLI::Range(0.05, 100.0));
  app.add_option("--stall-baseline-s", full_options.stall_baseline_s,
                 "--full: first time the machine's stalls this long with no node running (0: not)")
      ->check(CLI::Range(0.0, 3600.0));
  bool viz = false;
  int viz_rounds = 2;
  app.add_flag("--viz", viz,
               "--full: compare the node set without and with viz_node and one subscribed client");
  bool viz_attack = false;
  app.add_flag(
      "--viz-attack", viz_attack,
      "--viz: the client is bench/viz_attacker.mjs: one subscribed client while others attack the viewer");
  app.add_option("--viz-rounds", viz_rounds, "--viz: pairs of runs (A B B A ...)")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  app.add_option("--node", full_options.node_program, "--viz: the node.js program")->capture_default_str();
  int robots = 0;
  double robots_duration = 5.0, robots_dt = 1e-3;
  app.add_option("--robots", robots, "also run this many arms in one domain in lockstep (0: none)")
      ->check(CLI::Range(0, 11));
  app.add_option("--robots-duration", robots_duration, "simulated seconds of each arm")
      ->capture_default_str();
  app.add_option("--robots-dt", robots_dt, "the arms' step [s]")->capture_default_str();
  bool full_lockstep = false;
  std::vector<std::string> build_dirs;
  ntvarm::bench::FullLockstepOptions lockstep_options;
  app.add_flag("--full-lockstep", full_lockstep,
               "also the full node set in lockstep: steps/s, CPU time per step per node");
  app.add_option("--build", build_dirs,
                 "--full-lockstep: LABEL=BIN_DIR of a build to compare (repeatable; default: this one's)");
  std::vector<std::string> build_cpus;
  app.add_option(
      "--build-cpus", build_cpus,
      "--full-lockstep: LABEL=CPU[,CPU...]: the CPUs that build's nodes start on (repeatable; default: "
      "any); the same BIN_DIR under two labels compares placements");
  std::vector<std::string> build_nice;
  app.add_option(
      "--build-nice", build_nice,
      "--full-lockstep: LABEL=N: that build's scenario sets background_nice N (repeatable; default: "
      "the scenario's default); N=0 starts every node as a launcher without the setting did");
  app.add_option("--full-steps", lockstep_options.steps, "--full-lockstep: steps per run")
      ->capture_default_str();
  app.add_option("--full-reps", lockstep_options.reps, "--full-lockstep: runs per build")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  app.add_flag("--callgrind", lockstep_options.callgrind,
               "--full-lockstep: one more run per build with every node under callgrind (instructions/step)");
  app.add_option("--callgrind-steps", lockstep_options.callgrind_steps, "--callgrind: steps of that run")
      ->capture_default_str();
  std::string work_dir;
  app.add_option("--work-dir", work_dir, "keep the runs' files (logs, summaries) in this folder");
  const CLI::Option* pong_option =
      app.add_option("--pong-domain", pong_domain, "internal: be the ping-pong's answering process")
          ->group("");
  CLI11_PARSE(app, argc, argv);
  if (pong_option->count() > 0) return pong(pong_domain, steps);
  const std::string bin = bin_dir(argv[0]);
  const std::string dir = !work_dir.empty() ? work_dir
                                            : std::filesystem::temp_directory_path().string() +
                                                  "/bench_loop_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const unsigned domain = static_cast<unsigned>(tp::test_domain_id());
  const std::string load_before = load_average();
  try {
    json pingpong_rounds = json::array(), loop_rounds = json::array();
    double pingpong_time = 0.0, loop_time = 0.0, loop_steps = 0.0;
    for (int r = 0; r < rounds && !skip_lockstep; ++r) {
      const auto measure_pingpong = [&] {
        const double rate = ping(bin, domain, steps, dir, std::to_string(r));
        pingpong_rounds.push_back(rate);
        pingpong_time += static_cast<double>(steps) / rate;
      };
      const auto measure_loop = [&] {
        const json s = run_loop(bin, domain, "lockstep", static_cast<double>(steps) * 1e-3, dir, 0, -1,
                                "lockstep_" + std::to_string(r));
        const double n = s["steps"].get<double>(), t = s["wall_time_s"].get<double>();
        loop_rounds.push_back(n / t);
        loop_steps += n;
        loop_time += t;
      };
      if (r % 2 == 0) {
        measure_pingpong();
        measure_loop();
      } else {
        measure_loop();
        measure_pingpong();
      }
    }
    json out{{"load_average_before", load_before}, {"damon", damon_states()}};
    if (!skip_lockstep) {
      // Each round's ratio pairs measurements made a few seconds apart; their median resists a load spike
      // that hits one round.
      std::vector<double> round_ratios;
      for (int r = 0; r < rounds; ++r) {
        round_ratios.push_back(loop_rounds[r].get<double>() / pingpong_rounds[r].get<double>());
      }
      std::sort(round_ratios.begin(), round_ratios.end());
      const double median_ratio = rounds % 2
                                      ? round_ratios[rounds / 2]
                                      : 0.5 * (round_ratios[rounds / 2 - 1] + round_ratios[rounds / 2]);
      const double loop_rate = loop_steps / loop_time;
      const double pingpong = static_cast<double>(steps) * rounds / pingpong_time;
      out["loop_steps_per_s"] = loop_rate;
      out["pingpong_roundtrips_per_s"] = pingpong;
      out["ratio"] = loop_rate / pingpong;
      out["ratio_median_of_rounds"] = median_ratio;
      out["lockstep_steps"] = steps;
      out["rounds"] = rounds;
      out["loop_steps_per_s_by_round"] = loop_rounds;
      out["pingpong_roundtrips_per_s_by_round"] = pingpong_rounds;
    }
    if (full_lockstep) {
      for (const std::string& b : build_dirs) {
        const auto eq = b.find('=');
        if (eq == std::string::npos || eq == 0)
          throw std::invalid_argument("--build wants LABEL=BIN_DIR: " + b);
        lockstep_options.builds.emplace_back(b.substr(0, eq), b.substr(eq + 1));
      }
      if (lockstep_options.builds.empty()) lockstep_options.builds.emplace_back("this", bin);
      // LABEL=VALUE of a --build: the label and the value, or an error naming the option and its form.
      const auto split_known = [&](const std::string& b, const std::string& option, const std::string& form) {
        const auto eq = b.find('=');
        const std::string label = eq == std::string::npos ? "" : b.substr(0, eq);
        const bool known = std::any_of(lockstep_options.builds.begin(), lockstep_options.builds.end(),
                                       [&](const auto& build) { return build.first == label; });
        if (!known) throw std::invalid_argument(option + " wants LABEL=" + form + " of a --build: " + b);
        return std::pair<std::string, std::string>(label, b.substr(eq + 1));
      };
      // A whole non-negative integer, or -1.
      const auto whole_number = [](const std::string& text) {
        std::size_t used = 0;
        int n = -1;
        try {
          n = std::stoi(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        return used == 0 || used != text.size() || n < 0 ? -1 : n;
      };
      for (const std::string& b : build_cpus) {
        const auto [label, list_text] = split_known(b, "--build-cpus", "CPU[,CPU...]");
        std::vector<int>& cpus = lockstep_options.build_cpus[label];
        std::stringstream list(list_text);
        for (std::string cpu; std::getline(list, cpu, ',');) {
          const int n = whole_number(cpu);
          if (n < 0) throw std::invalid_argument("--build-cpus: not a CPU number: " + cpu);
          cpus.push_back(n);
        }
        if (cpus.empty()) throw std::invalid_argument("--build-cpus: no CPU given: " + b);
      }
      for (const std::string& b : build_nice) {
        const auto [label, value] = split_known(b, "--build-nice", "N");
        const int n = whole_number(value);
        if (n < 0 || n > 19) throw std::invalid_argument("--build-nice: N must be 0..19: " + b);
        lockstep_options.build_nice[label] = n;
      }
      lockstep_options.dir = dir + "/full_lockstep";
      lockstep_options.domain = domain;
      out["full_lockstep"] = ntvarm::bench::run_full_lockstep(lockstep_options);
    }
    if (robots > 0) {
      ntvarm::bench::RobotsOptions ro;
      ro.bin_dir = bin;
      ro.dir = dir + "/robots";
      ro.domain = domain;
      ro.robots = robots;
      ro.dt = robots_dt;
      ro.duration = robots_duration;
      out.update(ntvarm::bench::run_robots(ro));
    }
    if (!skip_realtime && full && viz) {
      full_options.bin_dir = bin;
      full_options.domain = domain;
      full_options.seconds = realtime_seconds;
      full_options.rt_priority = rt_priority;
      full_options.stall_monitor = !no_stall_monitor;
      full_options.viz_client_script = std::string(NTVARM_SOURCE_DIR) +
                                       (viz_attack ? "/bench/viz_attacker.mjs" : "/bench/viz_subscriber.mjs");
      full_options.js_dir = std::string(NTVARM_SOURCE_DIR) + "/tests/js";
      std::vector<double> with, without;
      json runs = json::array();
      for (int r = 0; r < 2 * viz_rounds; ++r) {
        full_options.viz = r % 4 == 1 || r % 4 == 2;  // A B B A: a drift of the machine hits both alike
        full_options.dir = dir + "/full_" + std::to_string(r) + (full_options.viz ? "_viz" : "_plain");
        const json res = ntvarm::bench::run_full_node_set(full_options);
        const double p50 = res.at("latency_p50_us").get<double>();
        (full_options.viz ? with : without).push_back(p50);
        json run = {{"viz", full_options.viz}};
        for (const char* key : {"latency_p50_us", "latency_p99_us", "deadline_misses", "missed_periods",
                                "cpu_share", "viz", "viz_client"}) {
          if (res.contains(key)) run[key] = res[key];
        }
        runs.push_back(run);
      }
      const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
      };
      out["realtime_seconds"] = realtime_seconds;
      out["viz_comparison"] = {{"client", full_options.viz_client_script},
                               {"runs", runs},
                               {"p50_without_us", median(without)},
                               {"p50_with_us", median(with)},
                               {"p50_ratio", median(with) / median(without)},
                               {"within_5_percent", median(with) <= 1.05 * median(without)}};
    } else if (!skip_realtime && full) {
      full_options.bin_dir = bin;
      full_options.dir = dir + "/full";
      full_options.domain = domain;
      full_options.seconds = realtime_seconds;
      full_options.rt_priority = rt_priority;
      full_options.stall_monitor = !no_stall_monitor;
      out["realtime_seconds"] = realtime_seconds;
      out.update(ntvarm::bench::run_full_node_set(full_options));
    } else if (!skip_realtime) {
      const json rt =
          run_loop(bin, domain, "realtime", realtime_seconds, dir, rt_priority, rt_cpu, "realtime");
      out["realtime_seconds"] = realtime_seconds;
      // The plant's figures under the names --full reports them by, but for two that would be ambiguous here.
      for (const auto& [to, from] : std::initializer_list<std::pair<const char*, const char*>>{
               {"realtime_steps", "steps"},
               {"deadline_misses", "deadline_misses"},
               {"missed_periods", "missed_periods"},
               {"latency_p50_us", "latency_p50_us"},
               {"latency_p99_us", "latency_p99_us"},
               {"latency_max_us", "latency_max_us"},
               {"state_lateness_p50_us", "state_lateness_p50_us"},
               {"state_lateness_p99_us", "state_lateness_p99_us"},
               {"state_lateness_max_us", "state_lateness_max_us"},
               {"fifo_priority", "fifo_priority"},
               {"memory_locked", "memory_locked"},
               {"realtime_cpu", "cpu"}}) {
        if (rt.contains(from)) out[to] = rt[from];
      }
    }
    out["load_average_after"] = load_average();
    std::printf("%s\n", out.dump(2).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_loop: %s (the runs' files are kept in %s)\n", e.what(), dir.c_str());
    return 1;
  }
  if (work_dir.empty()) std::filesystem::remove_all(dir);
  return 0;
}
