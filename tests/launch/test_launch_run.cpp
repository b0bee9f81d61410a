// `ntv launch` end to end on the default scenario, shortened: the run folder and its summary; a node killed
// mid-run is named with its exit status and nothing is left running; Ctrl-C stops every node.

#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "realtime_privilege.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ntvarm::testing::ChildProcess;

const std::string kScenario = std::string(NTVARM_SCENARIOS_DIR) + "/default.yaml";

std::string run_dir(const std::string& name) {
  const std::string dir = "test_scratch/launch_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  return dir;
}

std::string domain(int offset) { return std::to_string(ntvarm::transport::test_domain_id(offset)); }

// Processes whose command line names this domain (the nodes a launcher started on it).
int processes_on_domain(const std::string& d) {
  const std::string cmd = "pgrep -c -f -- '--domain " + d + "( |$)' > pgrep.out; cat pgrep.out";
  FILE* p = ::popen(cmd.c_str(), "r");
  int count = 0;
  if (p != nullptr) {
    if (std::fscanf(p, "%d", &count) != 1) count = 0;
    ::pclose(p);
  }
  return count;
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

bool wait_for_file_text(const std::string& path, const std::string& text, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream in(path);
    std::string all((std::istreambuf_iterator<char>(in)), {});
    if (all.find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(Launch, DefaultScenarioWritesTheRunFolder) {
  const std::string dir = run_dir("default"), d = domain(40);
  // 3 s, judged from 2 s on: the window of Section 6.5.3's tracking claim, which this scenario is.
  ChildProcess launch("bin/ntv", {"launch", kScenario, "--set", "duration=3", "--set", "transient=2",
                                  "--run-dir", dir, "--domain", d, "--no-plot", "--quiet"});
  ASSERT_EQ(launch.wait_for(std::chrono::seconds(60)), 0);
  for (const char* f :
       {"scenario.yaml", "controller.yaml", "plant.csv", "plant_summary.json", "commands.csv",
        "recording.mcap", "summary.json", "logs/plant.log", "logs/controller.log", "logs/recorder.log"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  }
  const json s = read_json(dir + "/summary.json");
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(1);
  EXPECT_EQ(s["domain"].get<int>(), std::stoi(d));
  // 3 s at 500 Hz: steps 0..1499 logged with the command each applied; none rejected.
  EXPECT_EQ(s["tracking"]["samples"].get<int>(), 1500) << s.dump(1);
  EXPECT_EQ(s["plant"]["commands_applied"].get<int>(), 1500);
  EXPECT_EQ(s["rejected_commands"].get<int>(), 0);
  ASSERT_EQ(s["tracking"]["max_abs_error"].size(), 2u);
  // No a-priori bound of the adaptive law's transient from A = 0 is finite here (Theorem 6.2's ellipsoid
  // needs the disturbance and model bounds), so the bound is the thesis's own for this setting: 6.5.3 slow
  // tracking (Fig. 6.4), |e| < 0.1 rad after 2 s; an arm the loop did not track is off by ~1 rad (q_d - q0).
  for (const auto& e : s["tracking"]["max_abs_error"]) EXPECT_LT(e.get<double>(), 0.1) << s.dump(1);
  EXPECT_TRUE(s["tracking"]["finite"].get<bool>());
  EXPECT_GT(fs::file_size(dir + "/recording.mcap"), 1000u);
  // The recording holds every state and command once, by their own step and sequence numbers (not the
  // nodes' counters): steps 0..1500 (the plant also publishes the state after its last step).
  const json& states = s["delivery"]["contents"]["states"]["ntvarm/joint_state"]["0"];
  EXPECT_EQ(states["first_step"], 0) << states;
  EXPECT_EQ(states["last_step"], 1500) << states;
  EXPECT_EQ(states["missing"], 0) << states;
  EXPECT_EQ(states["repeated"], 0) << states;
  const json& commands = s["delivery"]["contents"]["commands"]["ntvarm/joint_command"]["0"]["controller"];
  EXPECT_GE(commands["samples"].get<int>(), 1500) << commands;
  EXPECT_EQ(commands["missing"], 0) << commands;
  EXPECT_EQ(commands["repeated"], 0) << commands;
  std::ifstream scenario(dir + "/scenario.yaml");
  const std::string as_run((std::istreambuf_iterator<char>(scenario)), {});
  EXPECT_NE(as_run.find("domain: " + d), std::string::npos) << as_run;
  EXPECT_EQ(processes_on_domain(d), 0);
}

// The last CPU this process may use: where a scheduled run puts its loop.
int last_usable_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return -1;
  int last = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) last = c;
  }
  return last;
}

// A realtime run with `scheduling:` runs the loop as bench_loop --full does: plant, wire and controller at
// priority + 2, + 1 and + 0, the plant writing its states at priority - 1, plant and controller bound to the
// last CPU (when the machine grants SCHED_FIFO; else all time-shared), and the plant taking the commands in
// its receive thread.
TEST(Launch, SchedulingPlacesTheRealtimeLoop) {
  const std::string dir = run_dir("scheduled"), d = domain(44);
  ChildProcess launch("bin/ntv", {"launch", kScenario, "--set", "duration=1", "--set", "transient=0.5",
                                  "--set", "mode=realtime", "--set", "scheduling.priority=60", "--set",
                                  "wire={}", "--run-dir", dir, "--domain", d, "--no-plot", "--quiet"});
  ASSERT_EQ(launch.wait_for(std::chrono::seconds(60)), 0);
  const json s = read_json(dir + "/summary.json");
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(1);
  const json plant = read_json(dir + "/plant_summary.json"),
             controller = read_json(dir + "/controller_summary.json"),
             wire = read_json(dir + "/wire_summary.json");
  EXPECT_EQ(plant["cpu"].get<int>(), last_usable_cpu()) << plant.dump(1);
  EXPECT_EQ(controller["cpu"].get<int>(), last_usable_cpu()) << controller.dump(1);
  EXPECT_GT(plant["receive_thread_commands"].get<int>(), 400) << plant.dump(1);  // of 500
  EXPECT_EQ(processes_on_domain(d), 0);
  // The priority ladder is what this test is about: where the machine refuses SCHED_FIFO the nodes run
  // time-shared and there is nothing to check.
  if (const std::string refused = ntvarm::testing::fifo_refused(62); !refused.empty())
    GTEST_SKIP() << refused;
  EXPECT_EQ(plant["fifo_priority"].get<int>(), 62) << plant.dump(1);
  EXPECT_EQ(plant["state_write_priority"].get<int>(), 59) << plant.dump(1);
  EXPECT_EQ(wire["fifo_priority"].get<int>(), 61) << wire.dump(1);
  EXPECT_EQ(controller["fifo_priority"].get<int>(), 60) << controller.dump(1);
}

TEST(Launch, RefusesAMalformedScenarioBeforeStartingAnything) {
  const std::string dir = run_dir("refused"), d = domain(41);
  ChildProcess launch("bin/ntv", {"launch", kScenario, "--set", "controller.trajectory.typo=1", "--run-dir",
                                  dir, "--domain", d, "--no-plot"});
  EXPECT_EQ(launch.wait_for(std::chrono::seconds(20)), 2);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(processes_on_domain(d), 0);
}

TEST(Launch, KilledNodeIsNamedAndTheOthersStop) {
  const std::string dir = run_dir("killed"), d = domain(42);
  ChildProcess launch("bin/ntv", {"launch", kScenario, "--set", "duration=600", "--run-dir", dir, "--domain",
                                  d, "--no-plot", "--quiet"});
  ASSERT_TRUE(wait_for_file_text(dir + "/logs/plant.log", "mode", std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(std::system(("pkill -KILL -f -- 'controller_node.*--domain " + d + "( |$)'").c_str()), 0);
  EXPECT_EQ(launch.wait_for(std::chrono::seconds(30)), 1);
  const json s = read_json(dir + "/summary.json");
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_EQ(s["failure"].get<std::string>(), "node 'controller' failed (killed by signal 9 (SIGKILL))");
  EXPECT_EQ(processes_on_domain(d), 0);
}

TEST(Launch, InterruptStopsEveryNode) {
  const std::string dir = run_dir("interrupt"), d = domain(43);
  ChildProcess launch("bin/ntv", {"launch", kScenario, "--set", "duration=600", "--run-dir", dir, "--domain",
                                  d, "--no-plot", "--quiet"});
  ASSERT_TRUE(wait_for_file_text(dir + "/logs/plant.log", "mode", std::chrono::seconds(30)));
  launch.kill(SIGINT);
  EXPECT_EQ(launch.wait_for(std::chrono::seconds(30)), 1);
  const json s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["failure"].get<std::string>(), "stopped on request");
  EXPECT_EQ(processes_on_domain(d), 0);
  // The recorder was stopped, not killed: its file is complete and readable.
  EXPECT_NE(s["nodes"]["recorder"]["exit"].get<std::string>().find("exit status 0"), std::string::npos)
      << s.dump(1);
}

// The nice value of every process on the domain, by its program's name ("plant_node", "recorder", ...).
std::map<std::string, int> nice_by_program(const std::string& d) {
  std::map<std::string, int> nice;
  FILE* p = ::popen("ps -eo ni=,args=", "r");
  if (p == nullptr) return nice;
  char line[4096];
  const std::string tag = "--domain " + d;
  while (std::fgets(line, sizeof line, p) != nullptr) {
    const std::string l(line);
    const auto at = l.find(tag);
    if (at == std::string::npos || (l.size() > at + tag.size() && std::isdigit(l[at + tag.size()]))) continue;
    int ni = 0;
    char program[1024] = {};
    if (std::sscanf(line, "%d %1023s", &ni, program) != 2) continue;
    nice[fs::path(program).filename().string()] = ni;
  }
  ::pclose(p);
  return nice;
}

// With background_nice the launcher starts the estimator and the recorder that many levels below itself and
// the loop's nodes at its own level.
TEST(Launch, TheNodesOutsideTheLoopRunBelowIt) {
  const std::string dir = run_dir("nice"), d = domain(45);
  ChildProcess launch(
      "bin/ntv", {"launch", kScenario, "--set", "duration=600", "--set", "estimator={}", "--set", "wire={}",
                  "--set", "background_nice=10", "--run-dir", dir, "--domain", d, "--no-plot", "--quiet"});
  ASSERT_TRUE(wait_for_file_text(dir + "/logs/plant.log", "mode", std::chrono::seconds(30)));
  const std::map<std::string, int> nice = nice_by_program(d);
  launch.kill(SIGINT);
  EXPECT_EQ(launch.wait_for(std::chrono::seconds(30)), 1);
  errno = 0;
  const int own = ::getpriority(PRIO_PROCESS, 0);
  ASSERT_EQ(errno, 0);
  const int below = std::min(own + 10, 19);  // the kernel caps a nice value at 19
  const std::map<std::string, int> expected{
      {"ntv", own},       {"plant_node", own},       {"controller_node", own},
      {"wire_node", own}, {"estimator_node", below}, {"recorder", below}};
  EXPECT_EQ(nice, expected) << "own nice " << own;
  EXPECT_EQ(processes_on_domain(d), 0);
}

}  // namespace
