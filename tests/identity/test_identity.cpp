// Identity, runs and requests end to end (`ntv launch` as a child process):
// - a participant flooding the loop's topics with mutated copies during a lockstep 7.5 run leaves plant.csv
//   bit for bit the clean run's, the estimator publishes the clean count, and every node reports drops;
// - the same run with both CPUs kept busy is bit for bit the clean run;
// - two launches on one domain at once: each runs isolated in its run's partition, bit for bit the clean run;
// - a scenario's scheduled switch (`at:` a time) takes effect at exactly its step, and the run repeats;
// - under load (a recorder on everything, both CPUs busy), `ntv switch` and `ntv wire set` requests against a
//   realtime run are each answered and applied exactly once;
// - `ntv sim` requests are acted on once per request id: a late copy of an old PAUSE does not pause the run
//   again after a RESUME.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "loop_flooder.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ntvarm::testing::ChildProcess;
using ntvarm::testing::read_file;

const std::string kStct = std::string(NTVARM_SOURCE_DIR) + "/experiments/7.5/stct.yaml";

std::string scratch(const std::string& name) {
  const std::string dir = "test_scratch/identity_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  return dir;
}

int domain(int offset) { return ntvarm::transport::test_domain_id(offset); }

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return json();
  return json::parse(in, nullptr, false);
}

std::vector<std::string> launch_args(const std::string& scenario, const std::string& dir, int d,
                                     const std::vector<std::string>& sets) {
  std::vector<std::string> a{"launch",   scenario,          "--run-dir", dir,
                             "--domain", std::to_string(d), "--no-plot", "--quiet"};
  for (const auto& s : sets) a.insert(a.end(), {"--set", s});
  return a;
}

// 7.5 shortened to 1 s (1000 lockstep steps, 100 estimates).
const std::vector<std::string> kShort{"duration=1", "transient=0.5"};

std::uint64_t dropped_total(const json& summary) {
  std::uint64_t n = 0;
  if (summary.contains("dropped")) {
    for (const auto& [reason, count] : summary["dropped"].items()) n += count.get<std::uint64_t>();
  }
  return n;
}

class IdentityRuns : public ::testing::Test {
 protected:
  // One clean run of the shortened 7.5 scenario, the oracle of the others (a run of the same code with no
  // disturbance: lockstep makes it a function of its inputs).
  static void SetUpTestSuite() {
    clean_dir_ = new std::string(scratch("clean"));
    ChildProcess launch("bin/ntv", launch_args(kStct, *clean_dir_, domain(70), kShort));
    clean_exit_ = launch.wait_for(std::chrono::seconds(120));
  }
  static void TearDownTestSuite() { delete clean_dir_; }
  void SetUp() override {
    ASSERT_EQ(clean_exit_, 0) << "the clean run failed";
    ASSERT_TRUE(read_json(*clean_dir_ + "/summary.json")["success"].get<bool>());
  }
  static std::string clean(const std::string& file) { return read_file(*clean_dir_ + "/" + file); }

  static std::string* clean_dir_;
  static int clean_exit_;
};
std::string* IdentityRuns::clean_dir_ = nullptr;
int IdentityRuns::clean_exit_ = -1;

TEST_F(IdentityRuns, FloodedLockstepRunIsBitForBitTheCleanRun) {
  const std::string dir = scratch("flooded");
  const int d = domain(71);
  ntvarm::test::LoopFlooder flooder(static_cast<std::uint32_t>(d));
  ChildProcess launch("bin/ntv", launch_args(kStct, dir, d, kShort));
  ASSERT_EQ(launch.wait_for(std::chrono::seconds(180)), 0);
  const ntvarm::test::FloodCounts flood = flooder.stop();
  EXPECT_GT(flood.sent, 1000u) << "the flood must have run during the run (seen " << flood.seen << ")";
  const std::string plant = read_file(dir + "/plant.csv");
  ASSERT_FALSE(plant.empty());
  EXPECT_TRUE(plant == clean("plant.csv")) << "plant.csv differs from the clean run's";
  const json estimator = read_json(dir + "/estimator_summary.json");
  const json clean_estimator = read_json(*clean_dir_ + "/estimator_summary.json");
  EXPECT_EQ(estimator["estimates"], clean_estimator["estimates"]);
  EXPECT_EQ(estimator["estimates"].get<int>(), 100);
  // Every node says what it dropped.
  const json plant_summary = read_json(dir + "/plant_summary.json");
  EXPECT_GT(plant_summary["rogue_commands"].get<std::uint64_t>(), 0u) << plant_summary.dump(1);
  const json controller = read_json(dir + "/controller_summary.json");
  EXPECT_GT(controller["dropped"].value("state_wrong_writer", 0u), 0u) << controller.dump(1);
  EXPECT_GT(controller["dropped"].value("estimate_wrong_writer", 0u), 0u) << controller.dump(1);
  EXPECT_FALSE(controller["timing_dependent"].get<bool>());
  EXPECT_GT(estimator["dropped"].value("state_wrong_writer", 0u), 0u) << estimator.dump(1);
  EXPECT_GT(estimator["dropped"].value("command_wrong_writer", 0u), 0u) << estimator.dump(1);
  EXPECT_EQ(dropped_total(read_json(*clean_dir_ + "/controller_summary.json")), 0u);
}

// Both CPUs kept busy by two spinning processes: the lockstep run waits (for discovery, peers, estimates)
// instead of going on differently, so plant.csv is the clean run's, and nothing says it depended on timing.
TEST_F(IdentityRuns, LockstepRunWithBothCpusBusyIsBitForBitTheCleanRun) {
  const std::string dir = scratch("loaded");
  std::vector<std::unique_ptr<ChildProcess>> spinners;
  for (int i = 0; i < 2; ++i) {
    spinners.push_back(
        std::make_unique<ChildProcess>("/bin/sh", std::vector<std::string>{"-c", "while :; do :; done"}));
  }
  ChildProcess launch("bin/ntv", launch_args(kStct, dir, domain(77), kShort));
  const int exit = launch.wait_for(std::chrono::seconds(240));
  spinners.clear();
  ASSERT_EQ(exit, 0) << "see " << dir;
  const std::string plant = read_file(dir + "/plant.csv");
  ASSERT_FALSE(plant.empty());
  EXPECT_TRUE(plant == clean("plant.csv")) << "plant.csv differs from the clean run's; see " << dir;
  const json controller = read_json(dir + "/controller_summary.json");
  EXPECT_FALSE(controller["timing_dependent"].get<bool>()) << controller.dump(1);
  EXPECT_EQ(controller["estimate_timeouts"].get<int>(), 0) << controller.dump(1);
}

TEST_F(IdentityRuns, TwoLaunchesOnOneDomainStayApart) {
  const std::string first = scratch("first"), second = scratch("second");
  const int d = domain(72);
  ChildProcess a("bin/ntv", launch_args(kStct, first, d, kShort));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto second_started = std::chrono::steady_clock::now();
  ChildProcess b("bin/ntv", launch_args(kStct, second, d, kShort));
  ASSERT_EQ(a.wait_for(std::chrono::seconds(180)), 0);
  const int b_exit = b.wait_for(std::chrono::seconds(180));
  const double b_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - second_started).count();
  EXPECT_TRUE(read_file(first + "/plant.csv") == clean("plant.csv")) << "the first run was disturbed";
  // The second runs isolated beside the first (its own partition): the clean run too.
  ASSERT_EQ(b_exit, 0);
  EXPECT_TRUE(read_file(second + "/plant.csv") == clean("plant.csv")) << "the second run was disturbed";
  const json sa = read_json(first + "/summary.json"), sb = read_json(second + "/summary.json");
  EXPECT_NE(sa["run_id"], sb["run_id"]);
  EXPECT_EQ(sa["rogue_writers"].get<int>(), 0);
  EXPECT_EQ(sb["rogue_writers"].get<int>(), 0);
  std::printf("second launch: isolated, ended after %.1f s (run %s beside %s)\n", b_wall,
              sb["run_id"].get<std::string>().c_str(), sa["run_id"].get<std::string>().c_str());
}

// Two controllers; at t = 0.5 s a scheduled switch to the second, blended over 20 steps.
const char* kSwitchScenario = R"(name: switches
robot: thesis2link
dt: 0.002
duration: 1
mode: lockstep
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
    - {name: ct, type: computed_torque, params: {kp: 400, kv: 40}}
  active: pd
  switches: [{at: 0.5, to: ct, blend: 20}]
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
)";

TEST(IdentityScheduledSwitch, SwitchesAtTheNamedStepAndRepeats) {
  const std::string base = scratch("switches");
  fs::create_directories(base);
  const std::string scenario = base + "/switches.yaml";
  std::ofstream(scenario) << kSwitchScenario;
  std::string plant[2], commands[2];
  for (int i = 0; i < 2; ++i) {
    const std::string dir = base + "/run" + std::to_string(i);
    ChildProcess launch("bin/ntv", launch_args(scenario, dir, domain(73), {}));
    ASSERT_EQ(launch.wait_for(std::chrono::seconds(120)), 0);
    plant[i] = read_file(dir + "/plant.csv");
    commands[i] = read_file(dir + "/commands.csv");
  }
  ASSERT_FALSE(plant[0].empty());
  EXPECT_TRUE(plant[0] == plant[1]) << "the run does not repeat";
  EXPECT_TRUE(commands[0] == commands[1]);
  // commands.csv: step, sim_time, controller, ...: pd up to step 249, ct from step 250 = 0.5 s / 2 ms.
  std::istringstream in(commands[0]);
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string step, time, controller;
    std::getline(cells, step, ',');
    std::getline(cells, time, ',');
    std::getline(cells, controller, ',');
    const int k = std::stoi(step);
    EXPECT_EQ(controller, k < 250 ? "pd" : "ct") << "step " << k;
    ++checked;
  }
  EXPECT_EQ(checked, 501);  // steps 0..500: the final state is answered too
}

// Realtime, 500 Hz, a wire and a recorder subscribed to everything; both CPUs kept busy by two spinning
// processes. NTVARM_IDENTITY_REQUESTS (default 10) switches and as many wire changes, sent concurrently.
const char* kRealtimeScenario = R"(name: requests
robot: thesis2link
dt: 0.002
duration: DURATION
mode: realtime
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
    - {name: ct, type: computed_torque, params: {kp: 400, kv: 40}}
  active: pd
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
recorder:
  compression: none
wire:
  relays:
    - {topic: ntvarm/joint_state, direction: state}
    - {topic: ntvarm/joint_command, direction: command}
)";

int request_count() {
  const char* n = std::getenv("NTVARM_IDENTITY_REQUESTS");
  return n != nullptr ? std::max(1, std::atoi(n)) : 10;
}

TEST(IdentityRequests, EveryRequestUnderLoadIsAnsweredAndAppliedOnce) {
  const int n = request_count();
  const std::string base = scratch("requests");
  fs::create_directories(base);
  std::string text = kRealtimeScenario;
  // Long enough for every request (each at most a few tenths of a second here), and then some.
  text.replace(text.find("DURATION"), 8, std::to_string(10 + n / 2));
  const std::string scenario = base + "/requests.yaml";
  std::ofstream(scenario) << text;
  std::vector<std::unique_ptr<ChildProcess>> spinners;
  for (int i = 0; i < 2; ++i) {
    spinners.push_back(
        std::make_unique<ChildProcess>("/bin/sh", std::vector<std::string>{"-c", "while :; do :; done"}));
  }
  const int d = domain(74);
  const std::string dir = base + "/run";
  ChildProcess launch("bin/ntv", launch_args(scenario, dir, d, {}));
  std::vector<int> switch_exits, wire_exits;
  std::vector<std::string> failures;
  std::thread switches([&] {
    for (int i = 0; i < n; ++i) {
      ChildProcess c("bin/ntv",
                     {"switch", i % 2 == 0 ? "ct" : "pd", "--domain", std::to_string(d), "--timeout", "20"},
                     base + "/switch.out");
      switch_exits.push_back(c.wait_for(std::chrono::seconds(30)));
    }
  });
  std::thread wires([&] {
    for (int i = 0; i < n; ++i) {
      ChildProcess c("bin/ntv",
                     {"wire", "set", "state", "delay=" + std::to_string(i % 3) + "ms", "--domain",
                      std::to_string(d), "--timeout", "20"},
                     base + "/wire.out");
      wire_exits.push_back(c.wait_for(std::chrono::seconds(30)));
    }
  });
  switches.join();
  wires.join();
  const int launch_exit = launch.wait_for(std::chrono::seconds(120));
  spinners.clear();
  // The run itself must have gone to its end; whether its realtime loop kept every deadline beside the
  // spinners (the launch's verdict) is not what this test is about, so it is only reported.
  const json plant = read_json(dir + "/plant_summary.json");
  ASSERT_TRUE(plant.is_object()) << "see " << dir;
  ASSERT_EQ(plant["steps"].get<int>(), (10 + n / 2) * 500) << "see " << dir;
  std::printf("launch exit %d (%s)\n", launch_exit,
              read_json(dir + "/summary.json").value("failure", std::string("success")).c_str());
  int answered_switches = 0, answered_wires = 0;
  for (int e : switch_exits) answered_switches += e == 0;
  for (int e : wire_exits) answered_wires += e == 0;
  EXPECT_EQ(answered_switches, n);
  EXPECT_EQ(answered_wires, n);
  // Applied once each: every switch alternates the controller, so each is one switch; each wire change one
  // change of the state relay.
  const json controller = read_json(dir + "/controller_summary.json");
  EXPECT_EQ(controller["requests"].get<int>(), n) << controller.dump(1);
  EXPECT_EQ(controller["switch_count"].get<int>(), n) << controller.dump(1);
  const json wire = read_json(dir + "/wire_summary.json");
  int changes = -1;
  for (const auto& r : wire["relays"]) {
    if (r["topic"] == "ntvarm/joint_state") changes = r["changes"].get<int>();
  }
  EXPECT_EQ(changes, n) << wire.dump(1);
  std::printf("%d switches and %d wire changes answered; controller saw %d copies (%d repeats)\n",
              answered_switches, answered_wires, controller["selects"].get<int>(),
              controller["repeated_requests"].get<int>());
}

// Runs `ntv args...`; returns the exit code, stdout in `out`.
int run_ntv(const std::vector<std::string>& args, const std::string& out_path, std::string* out) {
  ChildProcess c("bin/ntv", args, out_path);
  const int rc = c.wait_for(std::chrono::seconds(40));
  *out = read_file(out_path);
  return rc;
}

TEST(IdentitySimControl, EachRequestIdActsOnceAndEveryCopyIsAnswered) {
  const std::string base = scratch("sim");
  fs::create_directories(base);
  const int d = domain(76);
  const std::string dir = base + "/run";
  // Long enough never to end by itself here (150 000 lockstep steps); stopped by the last request.
  const std::string scenario = base + "/sim.yaml";
  std::ofstream(scenario) << R"(name: sim
robot: thesis2link
dt: 0.002
duration: 300
mode: lockstep
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 100, kv: 20}}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
)";
  ChildProcess launch("bin/ntv", launch_args(scenario, dir, d, {}));
  const std::string dom = std::to_string(d);
  std::string out;
  ASSERT_EQ(run_ntv({"sim", "pause", "--domain", dom, "--request-id", "11", "--timeout", "30"},
                    base + "/1.out", &out),
            0)
      << out;
  EXPECT_NE(out.find("paused"), std::string::npos) << out;
  ASSERT_EQ(run_ntv({"sim", "resume", "--domain", dom, "--request-id", "12", "--timeout", "30"},
                    base + "/2.out", &out),
            0)
      << out;
  EXPECT_NE(out.find("running"), std::string::npos) << out;
  // A copy of the first request, arriving late: answered, not acted on again (the run goes on).
  ASSERT_EQ(run_ntv({"sim", "pause", "--domain", dom, "--request-id", "11", "--timeout", "30"},
                    base + "/3.out", &out),
            0)
      << out;
  EXPECT_NE(out.find("running"), std::string::npos) << out;
  ASSERT_EQ(run_ntv({"sim", "stop", "--domain", dom, "--request-id", "13", "--timeout", "30"},
                    base + "/4.out", &out),
            0)
      << out;
  launch.wait_for(std::chrono::seconds(60));
  const json plant = read_json(dir + "/plant_summary.json");
  ASSERT_TRUE(plant.is_object()) << "see " << dir;
  EXPECT_EQ(plant["sim_requests"].get<int>(), 3) << plant.dump(1);
  EXPECT_GE(plant["repeated_sim_requests"].get<int>(), 1) << plant.dump(1);
  EXPECT_LT(plant["steps"].get<int>(), 150000) << "the stop request did not stop the run";
}

}  // namespace
