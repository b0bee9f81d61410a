#include "ntvarm/launch/launcher.hpp"

#include <poll.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/launch/delivery.hpp"
#include "ntvarm/launch/fault_steps.hpp"
#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/node_set.hpp"
#include "ntvarm/launch/process_memory.hpp"
#include "ntvarm/launch/recording_contents.hpp"
#include "ntvarm/launch/run_metrics.hpp"
#include "ntvarm/launch/run_verdict.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;
namespace tp = transport;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &tm);
  return buffer;
}

std::string make_run_dir(const Scenario& s, const LaunchOptions& o) {
  fs::path dir =
      o.run_dir.empty() ? fs::path(o.runs_dir) / (s.name + "-" + timestamp()) : fs::path(o.run_dir);
  if (o.run_dir.empty()) {
    // Two runs of one scenario in the same second get distinct folders.
    for (int i = 2; fs::exists(dir); ++i)
      dir = fs::path(o.runs_dir) / (s.name + "-" + timestamp() + "-" + std::to_string(i));
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw std::runtime_error("the run folder " + dir.string() + " exists and is not empty");
  }
  fs::create_directories(dir / "logs");
  return fs::absolute(dir).lexically_normal().string();
}

// Non-finite values are not JSON: a diverged run reports null.
json finite_or_null(const std::vector<double>& v) {
  json out = json::array();
  for (double x : v) out.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return out;
}

json final_estimate(const std::string& path) {
  std::ifstream in(path);
  std::string header, line, last;
  if (!in || !std::getline(in, header)) return nullptr;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  if (last.empty()) return nullptr;
  std::vector<std::string> names, cells;
  std::stringstream h(header), l(last);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
  json out = json::object();
  json values = json::array();
  for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) {
    double v = NAN;
    try {
      v = std::stod(cells[i]);
    } catch (const std::exception&) {
    }
    if (names[i].rfind("zeta", 0) == 0) {
      values.push_back(std::isfinite(v) ? json(v) : json(nullptr));
    } else {
      out[names[i]] = std::isfinite(v) ? json(v) : json(nullptr);
    }
  }
  out["parameters"] = values;
  return out;
}

// Unique on the host and across hosts in practice (wall clock in ns and the launcher's pid); a valid DDS
// partition name (no wildcard characters).
std::string make_run_id() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%llx-%d",
                static_cast<unsigned long long>(ts.tv_sec) * 1000000000ULL +
                    static_cast<unsigned long long>(ts.tv_nsec),
                static_cast<int>(getpid()));
  return buffer;
}

tp::ParticipantSettings launcher_settings(const Scenario& s, const std::string& run_id) {
  tp::ParticipantSettings settings = tp::node_settings("launcher", s.security_dir);
  settings.run_id = run_id;
  return settings;
}

struct RunningNode {
  NodeSpec spec;
  std::unique_ptr<ChildProcess> process;  // the current incarnation (a supervised node is restarted in place)
  std::ofstream log;
  std::optional<ExitStatus> exit;
  bool stop_sent = false;
  std::string series;  // the name of its memory series: the node's, "controller#2" for a restart
  std::uint64_t restarts = 0;
  // Killed by a fault with `down`: restarted at this step (lockstep) or simulated time (realtime), not at
  // once.
  std::optional<std::uint64_t> restart_at_step;
  std::optional<double> restart_at_time;
};

// A restarted node starts again on the same configuration file with --restart N: it writes its files next to
// its predecessor's ("commands.csv" -> "commands.restart1.csv") and a controller resumes the adaptive state
// its predecessor saved. A node without a file of its own (the viewer) has its summary path renamed so.
std::vector<std::string> restart_args(const NodeSpec& spec, std::uint64_t restart) {
  std::vector<std::string> args = spec.args;
  if (!spec.config_file.empty()) {
    args.insert(args.end(), {"--restart", std::to_string(restart)});
    return args;
  }
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--summary")
      args[i + 1] = restart_output_path(args[i + 1], static_cast<unsigned>(restart));
  }
  return args;
}

class NodeSetRun {
 public:
  NodeSetRun(const Scenario& s, const LaunchOptions& o, std::string run_dir, std::uint32_t domain)
      : s_(s),
        o_(o),
        files_{std::move(run_dir), make_run_id()},
        domain_(domain),
        participant_(tp::node_participant(domain, s.loopback, {}, launcher_settings(s, files_.run_id))),
        node_topic_(participant_),
        status_topic_(participant_),
        node_reader_(participant_, node_topic_, tp::QosProfile::latched(8).across_runs()),
        status_reader_(participant_, status_topic_, tp::QosProfile::latched()),
        control_topic_(participant_),
        control_writer_(participant_, control_topic_, tp::QosProfile::reliable()),
        plant_writers_(participant_, {"plant"}),
        pauses_(s.lockstep ? lockstep_pauses(s) : std::vector<plant::StepPause>{}),
        estimate_topic_(participant_),
        estimate_reader_(participant_, estimate_topic_, tp::QosProfile::keep_all()),
        estimator_writers_(participant_, {"estimator"}),
        memory_(files_.path("memory.csv")) {}

  LaunchResult run() {
    const auto started = started_;
    write_node_files(s_, files_);
    write_scenario_as_run();
    std::vector<NodeSpec> nodes = node_set(s_, files_, o_.bin_dir, domain_);
    print("launch: " + s_.name + " -> " + files_.dir + " (domain " + std::to_string(domain_) + ", run " +
          files_.run_id + ", " + (s_.lockstep ? "lockstep" : "realtime") + ", " + std::to_string(s_.steps()) +
          " steps of " + number(s_.dt) + " s)");
    std::string failure = start_and_run(nodes);
    stop_all();
    if (failure.empty()) failure = failures_after_the_end();
    const double wall = std::chrono::duration<double>(Clock::now() - started).count();
    LaunchResult r;
    r.run_dir = files_.dir;
    r.failure = failure;
    r.success = failure.empty();
    r.nodes_completed = r.success;
    r.summary_path = files_.path("summary.json");
    write_summary(r, wall);
    print(r.success ? "launch: finished in " + number(wall) + " s; summary " + r.summary_path
                    : "launch: FAILED: " + r.failure);
    return r;
  }

 private:
  static std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  void print(const std::string& line) const {
    if (o_.print) {
      o_.print(line);
    } else {
      std::cerr << line << std::endl;
    }
  }

  void write_scenario_as_run() const {
    YAML::Node doc = YAML::Clone(s_.document);
    doc["robot"] = s_.robot;
    doc["domain"] = domain_;
    doc["name"] = s_.name;
    std::ofstream out(files_.path("scenario.yaml"));
    out << "# as run by ntv launch from " << s_.source << "\n" << doc << "\n";
  }

  // Starts every node but the plant at once (each says READY when its endpoints matched those of the peers
  // it needs, some of which start after it), then the plant once every one of them is READY; then follows
  // the run until the plant ends. Returns the failure, empty when the run completed.
  std::string start_and_run(std::vector<NodeSpec>& specs) {
    for (NodeSpec& spec : specs) {
      const bool is_plant = spec.role == NodeRole::plant;
      if (is_plant) {
        if (std::string f = wait_ready(); !f.empty()) return f;
      }
      try {
        running_.push_back(
            RunningNode{spec,
                        std::make_unique<ChildProcess>(spec.program, spec.args, std::vector<std::string>{},
                                                       spec.start_cpus, spec.nice),
                        std::ofstream(), std::nullopt, false, spec.name, 0, std::nullopt, std::nullopt});
      } catch (const std::exception& e) {
        return "node '" + spec.name + "' could not start: " + e.what();
      }
      running_.back().log.open(files_.path("logs/" + spec.name + ".log"));
      if (is_plant) break;
    }
    return follow_plant();
  }

  // Every node started so far is ready when its NodeStatus in this run says READY (by its name); the viewer,
  // which announces none, when it printed its first line. On timeout the failure names who is not.
  std::string wait_ready() {
    const auto deadline = Clock::now() + std::chrono::duration<double>(o_.ready_timeout_s);
    const auto not_ready = [&] {
      std::vector<std::string> out;
      for (const RunningNode& n : running_) {
        const bool ready =
            n.spec.role == NodeRole::viz ? lines_seen_[n.spec.name] > 0 : ready_.count(n.spec.name) != 0;
        if (!ready) out.push_back(n.spec.name);
      }
      return out;
    };
    for (;;) {
      pump(std::chrono::milliseconds(20));
      if (std::string f = check_exits(); !f.empty()) return f;
      if (stop_requested()) return "stopped on request";
      const std::vector<std::string> missing = not_ready();
      if (missing.empty()) return "";
      if (Clock::now() >= deadline) {
        std::string names;
        for (const std::string& m : missing) names += (names.empty() ? "'" : ", '") + m + "'";
        return "node " + names + " was not ready after " + number(o_.ready_timeout_s) +
               " s (no READY in its NodeStatus; the plant was not started)";
      }
    }
  }

  std::string follow_plant() {
    double next_report = 0.1;
    const auto start = Clock::now();
    double last_line = 0.0;
    for (;;) {
      pump(std::chrono::milliseconds(50));
      if (s_.lockstep) {
        if (std::string f = act_at_pause(); !f.empty()) return f;
      } else {
        inject_faults();
        if (std::string f = restart_when_due(); !f.empty()) return f;
      }
      if (std::string f = check_exits(); !f.empty()) return f;
      RunningNode& plant = running_.back();
      if (plant.exit) return "";  // check_exits reported a failed plant already
      if (stop_requested()) return "stopped on request";
      if (o_.progress && s_.duration > 0.0) {
        const double fraction = sim_time_ / s_.duration;
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        if (fraction >= next_report && wall - last_line >= 2.0) {
          print("launch: t = " + number(std::round(sim_time_ * 100) / 100) + " / " + number(s_.duration) +
                " s (" + std::to_string(static_cast<int>(fraction * 100)) + " %), " +
                number(std::round(wall * 10) / 10) + " s wall");
          last_line = wall;
          next_report = std::floor(fraction * 10 + 1) / 10;
        }
      }
    }
  }

  bool stop_requested() const { return o_.stop_requested && o_.stop_requested(); }

  // A node that ends before the plant finished is a failure unless it stops by itself at the duration and
  // ended well; the plant ending with an error is one too.
  std::string check_exits() {
    const bool plant_done =
        !running_.empty() && running_.back().spec.role == NodeRole::plant && running_.back().exit;
    for (RunningNode& n : running_) {
      if (n.exit) continue;
      n.exit = n.process->poll_exit();
      if (!n.exit) continue;
      drain(n);
      if (o_.verbose || !n.exit->success()) {
        print("launch: node '" + n.spec.name + "' ended (" + n.exit->describe() + "; logs/" + n.spec.name +
              ".log)");
      }
      if (n.stop_sent) continue;
      const bool failed = !n.exit->success() || (!n.spec.stops_by_itself && !plant_done);
      if (failed && !plant_done && supervised(n) && (n.restart_at_step || n.restart_at_time)) {
        print("launch: node '" + n.spec.name + "' ended (" + n.exit->describe() +
              "); down until its restart at " +
              (n.restart_at_step ? "step " + std::to_string(*n.restart_at_step)
                                 : "t = " + number(*n.restart_at_time)));
        continue;
      }
      if (failed && !plant_done && supervised(n)) {
        if (std::string f = restart(n); !f.empty()) return f;
        continue;
      }
      if (failed && !plant_done && tolerated(n)) {
        print("launch: node '" + n.spec.name + "' failed (" + n.exit->describe() +
              ") at t = " + number(sim_time_) + " s; the run goes on without it (supervise.tolerate)");
        lost_.push_back({{"node", n.spec.name}, {"exit", n.exit->describe()}, {"sim_time", sim_time_}});
        continue;
      }
      if (!n.exit->success()) return "node '" + n.spec.name + "' failed (" + n.exit->describe() + ")";
      if (!n.spec.stops_by_itself && !plant_done) return "node '" + n.spec.name + "' ended before the plant";
    }
    return "";
  }

  bool tolerated(const RunningNode& n) const {
    const auto& t = s_.supervise.tolerate;
    return std::find(t.begin(), t.end(), n.spec.name) != t.end();
  }

  bool supervised(const RunningNode& n) const {
    const auto& r = s_.supervise.restart;
    return std::find(r.begin(), r.end(), n.spec.name) != r.end();
  }

  // A supervised node died: recorded (summary.json "restarts") and started again, unless it used up its
  // restarts, which is the run's failure.
  std::string restart(RunningNode& n) {
    const std::string died = "node '" + n.spec.name + "' failed (" + n.exit->describe() + ")";
    json event = {{"node", n.spec.name},
                  {"exit", n.exit->describe()},
                  {"pid", n.process->pid()},
                  {"sim_time", sim_time_},
                  {"wall_s", std::chrono::duration<double>(Clock::now() - started_).count()}};
    if (n.restarts >= s_.supervise.max_restarts) {
      event["restarted"] = false;
      restarts_.push_back(event);
      return died + " and used up its " + std::to_string(s_.supervise.max_restarts) + " restarts";
    }
    ++n.restarts;
    const std::vector<std::string> args = restart_args(n.spec, n.restarts);
    print("launch: " + died + " at t = " + number(sim_time_) + " s; restarting it (restart " +
          std::to_string(n.restarts) + " of " + std::to_string(s_.supervise.max_restarts) + ")");
    try {
      n.process = std::make_unique<ChildProcess>(n.spec.program, args, std::vector<std::string>{},
                                                 n.spec.start_cpus, n.spec.nice);
    } catch (const std::exception& e) {
      return died + " and could not be restarted: " + e.what();
    }
    n.exit.reset();
    n.restart_at_step.reset();
    n.restart_at_time.reset();
    ready_.erase(n.spec.name);  // ready again once the new incarnation says so
    n.series = n.spec.name + "#" + std::to_string(n.restarts + 1);
    n.log << "---- launch: restart " << n.restarts << " (pid " << n.process->pid() << ")" << std::endl;
    event["restarted"] = true;
    event["restart"] = n.restarts;
    event["new_pid"] = n.process->pid();
    restarts_.push_back(event);
    return "";
  }

  // Realtime: the scenario's faults, a signal to a node once the plant's simulated time reached `at` (the
  // loop runs on meanwhile: where it lands depends on the machine; lockstep: act_at_pause).
  void inject_faults() {
    while (next_fault_ < s_.faults.size() && sim_time_ >= s_.faults[next_fault_].at)
      signal_fault(s_.faults[next_fault_++], std::nullopt);
  }

  // Signals the fault's node; returns it (null: not running). One killed with `down` is restarted later.
  RunningNode* signal_fault(const FaultSpec& f, std::optional<std::uint64_t> step) {
    json event = {{"node", f.node},
                  {"signal", f.signal_name},
                  {"at", f.at},
                  {"sim_time", sim_time_},
                  {"wall_s", std::chrono::duration<double>(Clock::now() - started_).count()}};
    if (step) event["step"] = *step;
    RunningNode* signalled = nullptr;
    for (RunningNode& n : running_) {
      if (n.spec.name != f.node || n.exit) continue;
      print("launch: fault: SIG" + f.signal_name + " to node '" + f.node + "' (pid " +
            std::to_string(n.process->pid()) + ") at t = " + number(sim_time_) + " s" +
            (step ? " (step " + std::to_string(*step) + ")" : ""));
      event["pid"] = n.process->pid();
      if (f.down > 0.0 && supervised(n)) {
        if (s_.lockstep) {
          n.restart_at_step = restart_step(s_, f);
        } else {
          n.restart_at_time = f.at + f.down;
        }
      }
      n.process->send(f.signal);
      signalled = &n;
    }
    faults_.push_back(event);
    return signalled;
  }

  // Realtime: a node killed with `down` is restarted once the plant's time passed at + down.
  std::string restart_when_due() {
    for (RunningNode& n : running_) {
      if (n.exit && n.restart_at_time && sim_time_ >= *n.restart_at_time) {
        if (std::string f = restart(n); !f.empty()) return f;
      }
    }
    return "";
  }

  // Lockstep: the plant stops before each of its configured pauses (lockstep_pauses) and says so. There the
  // step's faults are signalled, each signalled node has ended (check_exits restarts, tolerates or fails it),
  // the restarts due at this step are made and the restarted nodes are READY; then the plant resumes. Every
  // wait is bounded and its timeout fails the run: the fault never lands at another step.
  std::string act_at_pause() {
    if (next_pause_ < pauses_.size() && plant_step_ > pauses_[next_pause_].step) {
      return "the plant went on past fault step " + std::to_string(pauses_[next_pause_].step) +
             " before the launcher acted there (resumed by another SimControl request?)";
    }
    if (next_pause_ >= pauses_.size() || !plant_paused_ || plant_step_ != pauses_[next_pause_].step)
      return "";
    const std::uint64_t step = pauses_[next_pause_++].step;
    sim_time_ = static_cast<double>(step) * s_.dt;
    std::map<std::string, std::uint64_t> restarts_before;
    for (const RunningNode& n : running_) restarts_before[n.spec.name] = n.restarts;
    std::vector<std::pair<RunningNode*, int>> signalled;  // the node and the pid signalled
    const auto wait = [&](double seconds, const std::function<bool()>& done, const std::string& what) {
      const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
      for (;;) {
        if (std::string f = check_exits(); !f.empty()) return f;
        if (done()) return std::string();
        if (stop_requested()) return std::string("stopped on request");
        if (Clock::now() >= deadline)
          return "at fault step " + std::to_string(step) + ": " + what + " after " + number(seconds) + " s";
        pump(std::chrono::milliseconds(10));
      }
    };
    for (const FaultSpec& f : s_.faults) {
      if (fault_step(f.at, s_.dt, s_.steps()) != step) continue;
      // The estimator publishes the estimate stamped s once it holds the state and command of step s (every
      // `every` steps): the one due for step - 1 may still be on its way, and whether it went out before the
      // kill would be timing. So the kill waits for it.
      if (f.node == "estimator" && s_.estimator && step > 0) {
        const std::uint64_t every = std::max<std::uint64_t>(1, s_.estimator->settings.every);
        const std::uint64_t due = (step - 1) / every * every;
        if (std::string e = wait(
                o_.ready_timeout_s, [&] { return last_estimate_ && *last_estimate_ >= due; },
                "the estimator had not published its estimate stamped " + std::to_string(due));
            !e.empty())
          return e;
      }
      if (RunningNode* n = signal_fault(f, step)) signalled.emplace_back(n, n->process->pid());
    }
    for (const auto& [n, pid] : signalled) {
      const std::string name = n->spec.name;
      const int signalled_pid = pid;
      RunningNode* node = n;
      if (std::string f = wait(
              o_.stop_timeout_s, [&] { return node->exit || node->process->pid() != signalled_pid; },
              "node '" + name + "' had not ended");
          !f.empty())
        return f;
    }
    for (RunningNode& n : running_) {
      if (n.exit && n.restart_at_step && *n.restart_at_step == step) {
        if (std::string f = restart(n); !f.empty()) return f;
      }
    }
    for (RunningNode& n : running_) {
      if (n.restarts == restarts_before[n.spec.name]) continue;
      const std::string name = n.spec.name;
      if (std::string f = wait(
              o_.ready_timeout_s, [&] { return ready_.count(name) != 0; },
              "the restarted node '" + name + "' was not READY");
          !f.empty())
        return f;
    }
    return resume_plant(step);
  }

  // SIM_RESUME, re-sent until the plant's status answers it (the plant acts once per request id).
  std::string resume_plant(std::uint64_t step) {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    const std::uint64_t id =
        static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
    tp::Sample<msg::SimControl> c;
    c->robot_id = 0;
    c->command = ntvarm_msg_SIM_RESUME;
    c->request_id = id;
    const auto deadline = Clock::now() + std::chrono::duration<double>(o_.ready_timeout_s);
    while (plant_answered_ != id) {
      if (std::string f = check_exits(); !f.empty()) return f;
      if (running_.back().exit) return "";
      if (Clock::now() >= deadline)
        return "the plant did not resume after fault step " + std::to_string(step) + " within " +
               number(o_.ready_timeout_s) + " s";
      control_writer_.write(c);
      pump(std::chrono::milliseconds(100));
    }
    return "";
  }

  void drain(RunningNode& n) {
    for (;;) {
      const std::vector<std::string> lines = n.process->read_lines();
      if (lines.empty()) break;
      for (const std::string& l : lines) emit(n, l);
    }
  }

  void emit(RunningNode& n, const std::string& line) {
    ++lines_seen_[n.spec.name];
    n.log << line << std::endl;  // flushed: the log shows a live run
    if (!o_.verbose && !is_warning(line)) return;
    // spdlog lines already carry "[name]"; others (JSON summaries, tools) get it here.
    print(line.find("[" + n.spec.name + "]") != std::string::npos ? line : "[" + n.spec.name + "] " + line);
  }

  // A line the console shows without --verbose: spdlog's warning and error levels, and the "error:" lines of
  // the nodes that log without spdlog (wire_node, recorder).
  static bool is_warning(const std::string& line) {
    for (const char* mark : {"[warning]", "[error]", "[critical]", "error:", "warning:"}) {
      if (line.find(mark) != std::string::npos) return true;
    }
    return false;
  }

  void pump(std::chrono::milliseconds timeout) {
    std::vector<pollfd> fds;
    std::vector<RunningNode*> owners;
    for (RunningNode& n : running_) {
      if (n.process->output_fd() >= 0) {
        fds.push_back(pollfd{n.process->output_fd(), POLLIN, 0});
        owners.push_back(&n);
      }
    }
    if (!fds.empty()) {
      ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
    } else {
      std::this_thread::sleep_for(timeout);
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents != 0) {
        for (const std::string& l : owners[i]->process->read_lines()) emit(*owners[i], l);
      }
    }
    node_reader_.take_each([&](const msg::NodeStatus& st, const tp::SampleInfo& info) {
      if (!info.valid_data) return;
      if (std::string_view(st.run_id) != files_.run_id) {
        note_other_run(st);
        return;
      }
      const std::string name = st.node;
      if (st.state == ntvarm_msg_NODE_READY || st.state == ntvarm_msg_NODE_RUNNING) ready_.insert(name);
      if (st.state == ntvarm_msg_NODE_FAILED)
        print("launch: node '" + name + "' reports failure: " + st.detail);
    });
    // Only the plant's own status (by the node its writer's participant announces) moves the run on.
    status_reader_.take_each([&](const msg::PlantStatus& st, const tp::SampleInfo& info) {
      if (!info.valid_data || !plant_writers_.accepts(info.publication_handle)) return;
      sim_time_ = st.sim_time;
      plant_step_ = st.step;
      plant_paused_ = st.paused;
      plant_answered_ = st.last_request_id;
    });
    estimate_reader_.take_each([&](const msg::ParameterEstimate& e, const tp::SampleInfo& info) {
      if (!info.valid_data || !estimator_writers_.accepts(info.publication_handle)) return;
      last_estimate_ = std::max<std::uint64_t>(last_estimate_.value_or(0), e.step);
    });
    sample_memory();
  }

  // Another launch on this domain: its loop runs in its own partition, so the two do not mix; said once.
  void note_other_run(const msg::NodeStatus& st) {
    const std::string run(st.run_id);
    if (!other_runs_.insert(run).second) return;
    print("launch: domain " + std::to_string(domain_) + " also has run " + (run.empty() ? "(none)" : run) +
          " (node '" + std::string(st.node) + "'); this run " + files_.run_id + " is isolated from it");
    others_.push_back({{"run_id", run}, {"node", std::string(st.node)}});
  }

  // Every memory_sample_period_s of wall time: VmRSS and VmHWM of every node still running.
  void sample_memory() {
    if (o_.memory_sample_period_s <= 0.0) return;
    const auto now = Clock::now();
    if (now < next_memory_sample_) return;
    next_memory_sample_ = now + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(o_.memory_sample_period_s));
    const double wall = std::chrono::duration<double>(now - started_).count();
    for (RunningNode& n : running_) {
      if (n.exit) continue;
      if (const auto m = process_memory(n.process->pid()))
        memory_.add(n.series, n.process->pid(), wall, sim_time_, *m);
    }
  }

  // After the plant: the controller and estimator end by themselves at the duration; then the wire and, last,
  // the recorder (so it records the end of the traffic) are stopped with SIGINT; SIGKILL after the timeout.
  void stop_all() {
    const auto wait_for = [&](RunningNode& n, double seconds) {
      const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
      while (!n.exit && Clock::now() < deadline) {
        pump(std::chrono::milliseconds(20));
        n.exit = n.process->poll_exit();
        if (n.exit) {
          drain(n);
          if (o_.verbose || !n.exit->success())
            print("launch: node '" + n.spec.name + "' ended (" + n.exit->describe() + ")");
        }
      }
    };
    const bool completed = !running_.empty() && running_.back().spec.role == NodeRole::plant &&
                           running_.back().exit && running_.back().exit->success();
    for (auto it = running_.rbegin(); it != running_.rend(); ++it) {
      RunningNode& n = *it;
      if (n.exit) continue;
      if (completed && n.spec.stops_by_itself) {
        wait_for(n, o_.stop_timeout_s);
        if (n.exit) continue;
        print("launch: node '" + n.spec.name + "' did not end by itself; stopping it");
      }
      if (n.spec.role == NodeRole::recorder) wait_for(n, 0.3);  // the last samples reach it
      n.stop_sent = true;
      n.process->send(SIGINT);
      wait_for(n, o_.stop_timeout_s);
      if (!n.exit) {
        print("launch: node '" + n.spec.name + "' ignored SIGINT for " + number(o_.stop_timeout_s) +
              " s; killing it");
        n.process->send(SIGKILL);
        wait_for(n, 2.0);
        killed_.push_back(n.spec.name);
      }
    }
  }

  std::string failures_after_the_end() const {
    for (const RunningNode& n : running_) {
      if (n.exit && !n.exit->success() && !(n.stop_sent && n.exit->signal == SIGINT) && !tolerated(n)) {
        return "node '" + n.spec.name + "' failed at the end (" + n.exit->describe() + ")";
      }
    }
    if (!killed_.empty()) return "node '" + killed_.front() + "' had to be killed at the end";
    return "";
  }

  void write_summary(LaunchResult& r, double wall) const {
    json j;
    j["scenario"] = s_.name;
    j["description"] = s_.description;
    j["source"] = s_.source;
    j["robot"] = s_.robot;
    j["robot_notes"] = s_.robot_notes;
    j["mode"] = s_.lockstep ? "lockstep" : "realtime";
    j["dt"] = s_.dt;
    j["duration"] = s_.duration;
    j["seed"] = s_.seed;
    j["domain"] = domain_;
    j["run_id"] = files_.run_id;
    j["other_runs"] = others_;  // other launches seen on the domain (isolated from this one)
    j["wall_time_s"] = wall;
    json nodes = json::object();
    for (const RunningNode& n : running_) {
      nodes[n.spec.name] = {{"role", role_name(n.spec.role)},
                            {"exit", n.exit ? n.exit->describe() : "not ended"},
                            {"log", "logs/" + n.spec.name + ".log"},
                            {"restarts", n.restarts}};
    }
    j["nodes"] = nodes;
    j["restarts"] = restarts_;  // every death of a supervised node, restarted or not
    j["faults"] = faults_;      // the faults injected
    j["lost"] = lost_;          // nodes the run went on without (supervise.tolerate)
    std::optional<TrackingMetrics> metrics;
    std::string metrics_error;
    try {
      const JointwiseTrajectory reference =
          controller::make_trajectory(s_.controller.trajectory, s_.model.dof());
      const TrackingMetrics& m =
          metrics.emplace(tracking_metrics(files_.path("plant.csv"), reference, s_.transient));
      write_reference_csv(m, reference, files_.path("reference.csv"));
      j["tracking"] = {{"transient_s", m.transient},
                       {"max_abs_error", finite_or_null(m.max_abs_error)},
                       {"max_abs_error_whole_run", finite_or_null(m.max_abs_error_whole_run)},
                       {"rms_error", finite_or_null(m.rms_error)},
                       {"torque_rms", finite_or_null(m.torque_rms)},
                       {"max_abs_torque", finite_or_null(m.max_abs_torque)},
                       {"finite", m.finite},
                       {"hold_steps", m.hold_steps},
                       {"samples", m.samples},
                       {"final_time", m.final_time}};
    } catch (const std::exception& e) {
      metrics.reset();
      metrics_error = e.what();
      j["tracking"] = {{"error", e.what()}};
    }
    const json plant = read_json_file(files_.path("plant_summary.json"));
    j["plant"] = plant;
    // The nodes ending well is not success: the run itself must have gone right (launch/run_verdict.hpp).
    if (r.success) {
      r.failure = run_failure(s_, metrics, metrics_error, plant);
      r.success = r.failure.empty();
    }
    j["success"] = r.success;
    j["failure"] = r.failure;
    if (plant.is_object()) {
      std::uint64_t rejected = 0;
      if (const auto it = plant.find("rejected"); it != plant.end() && it->is_object()) {
        for (const auto& [reason, count] : it->items()) {
          if (count.is_number_unsigned()) rejected += count.get<std::uint64_t>();
        }
      }
      j["rejected_commands"] = rejected;
      j["deadline_misses"] = plant.value("deadline_misses", 0);
      j["rogue_writers"] = plant.value("rogue_writers", 0);
      j["rogue_commands"] = plant.value("rogue_commands", 0);
    }
    if (s_.estimator) j["final_estimate"] = final_estimate(files_.path("estimates.csv"));
    j["timing_dependent"] =
        run_timing_dependent(s_, plant, read_json_file(files_.path("controller_summary.json")));
    if (s_.wire) j["wire"] = read_json_file(files_.path("wire_summary.json"));
    if (s_.viz) j["viz"] = read_json_file(files_.path("viz_summary.json"));
    if (s_.recorder) {
      j["recording"] = "recording.mcap";
      // Every node writes <name>_summary.json at its end; a killed one writes none, and a restarted one only
      // covers its last incarnation, so the report is complete only for a run without restarts.
      std::map<std::string, json> published_by;
      for (const RunningNode& n : running_) {
        if (n.spec.role != NodeRole::recorder) {
          published_by[n.spec.name] = read_json_file(files_.path(n.spec.name + "_summary.json"));
        }
      }
      json delivery = delivery_report(published_by, read_json_file(files_.path("recorder_summary.json")));
      delivery["complete"] = delivery["complete"].get<bool>() && restarts_.empty();
      // The counters say what the nodes believe they wrote; the recording's own step and sequence numbers
      // say what arrived, independently of them.
      try {
        delivery["contents"] = recording_contents(files_.path("recording.mcap"));
      } catch (const std::exception& e) {
        delivery["contents"] = {{"error", e.what()}};
      }
      j["delivery"] = delivery;
    }
    j["memory"] = memory_.summary();
    j["memory_csv"] = "memory.csv";
    std::ofstream out(r.summary_path);
    out << j.dump(1) << "\n";
  }

  const Scenario& s_;
  const LaunchOptions& o_;
  RunFiles files_;
  std::uint32_t domain_;
  tp::Participant participant_;
  tp::Topic<msg::NodeStatus> node_topic_;
  tp::Topic<msg::PlantStatus> status_topic_;
  tp::Reader<msg::NodeStatus> node_reader_;
  tp::Reader<msg::PlantStatus> status_reader_;
  tp::Topic<msg::SimControl> control_topic_;
  tp::Writer<msg::SimControl> control_writer_;
  node::WriterFilter plant_writers_;
  std::vector<plant::StepPause> pauses_;  // lockstep: where the plant stops for the faults
  std::size_t next_pause_ = 0;
  std::uint64_t plant_step_ = 0, plant_answered_ = 0;
  bool plant_paused_ = false;
  tp::Topic<msg::ParameterEstimate> estimate_topic_;
  tp::Reader<msg::ParameterEstimate> estimate_reader_;  // the newest stamp, for an estimator's kill
  node::WriterFilter estimator_writers_;
  std::optional<std::uint64_t> last_estimate_;
  std::vector<RunningNode> running_;
  std::map<std::string, std::size_t> lines_seen_;
  std::set<std::string> ready_;
  std::set<std::string> other_runs_;
  json others_ = json::array();
  std::vector<std::string> killed_;
  double sim_time_ = 0.0;
  const Clock::time_point started_ = Clock::now();
  Clock::time_point next_memory_sample_ = started_;
  MemoryLog memory_;
  json restarts_ = json::array(), faults_ = json::array(), lost_ = json::array();
  std::size_t next_fault_ = 0;
};

}  // namespace

LaunchResult launch(const Scenario& scenario, const LaunchOptions& options) {
  for (const char* program : {"plant_node", "controller_node"}) {
    if (!fs::exists(fs::path(options.bin_dir) / program)) {
      throw std::runtime_error("no " + std::string(program) + " in " + options.bin_dir + " (build first)");
    }
  }
  const std::uint32_t domain = options.domain    ? *options.domain
                               : scenario.domain ? *scenario.domain
                                                 : static_cast<std::uint32_t>(tp::test_domain_id());
  NodeSetRun run(scenario, options, make_run_dir(scenario, options), domain);
  return run.run();
}

}  // namespace ntvarm::launch
