// Faults injected by the launcher (scenario `faults:`) into the node set, end to end with `ntv launch`:
//  - the controller killed mid-run (lockstep): the plant holds within `hold_after` periods, the supervised
//    controller is restarted, and it takes over from the plant's hold torque without a torque jump;
//  - in lockstep the kill lands at exactly its step (the plant pauses there for the launcher), so the same
//    run repeats bit for bit, also beside a busy machine;
//  - the estimator killed (lockstep): control goes on with the last estimate, no step goes unanswered;
//  - the plant killed: the controller notices and says so, the launcher reports the plant's failure;
//  - the controller stopped (SIGSTOP) for a second: the plant waits for it, the run is the undisturbed one.
// (Killing the recorder and recovering its file: tests/recorder_dds, RecoverAfterKillNine.)
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "launched_run.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ntvarm::testing::ChildProcess;
using ntvarm::testing::domain;
using ntvarm::testing::launch;
using ntvarm::testing::Launched;
using ntvarm::testing::read_json;
using ntvarm::testing::read_text;

// plant.csv: step, t, q, qd, q_true, qd_true, tau (n each), hold.
struct PlantLog {
  std::vector<std::vector<double>> tau;
  std::vector<int> hold;
};

PlantLog read_plant_log(const std::string& path, int dof) {
  PlantLog log;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || !(std::isdigit(static_cast<unsigned char>(line[0])))) continue;
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(std::stod(cell));
    const std::size_t tau0 = 2 + 4 * static_cast<std::size_t>(dof);
    if (cells.size() != tau0 + static_cast<std::size_t>(dof) + 1) continue;
    log.tau.emplace_back(cells.begin() + static_cast<long>(tau0),
                         cells.begin() + static_cast<long>(tau0 + dof));
    log.hold.push_back(static_cast<int>(cells.back()));
  }
  return log;
}

// The largest change of any joint's applied torque from one step to the next over steps [from, to).
double largest_step(const PlantLog& log, std::size_t from, std::size_t to) {
  double m = 0.0;
  for (std::size_t k = std::max<std::size_t>(from, 1); k < std::min(to, log.tau.size()); ++k) {
    for (std::size_t j = 0; j < log.tau[k].size(); ++j)
      m = std::max(m, std::abs(log.tau[k][j] - log.tau[k - 1][j]));
  }
  return m;
}

// The plant holds with zero torque, so the torque gap the restarted controller has to bridge is its whole
// torque, gravity included, wherever the kill lands. (With the gravity hold the gap is only the PD's feedback
// part, which passes through zero as the sine goes on: a kill that lands there leaves nothing to show.)
// Lockstep: the plant pauses before step 500 (t = 1 s), the launcher kills the controller there; the plant
// goes on without it for the fault's `down` of 2 steps (two missed periods, the hold engaged at the first),
// pauses before step 502, the launcher restarts the controller and resumes the plant once it is READY.
constexpr std::uint64_t kKillStep = 500, kRestartStep = 502;

std::string controller_kill_scenario(int blend_steps) {
  return R"(name: controller_kill
robot: thesis2link
dt: 0.002
duration: 4
mode: lockstep
seed: 3
plant: {hold_after: 1, hold_mode: zero}
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.25, amplitude: 0.5, offset: 0.5}
  takeover_blend_steps: )" +
         std::to_string(blend_steps) + R"(
supervise: {restart: [controller], max_restarts: 1}
faults:
  - {kill: controller, at: 1.0, down: 0.004}
)";
}

struct Handover {
  std::uint64_t last_commanded = 0, engaged = 0, released = 0;
  double natural = 0.0;   // largest per-step torque change of the running controller before the kill
  double handover = 0.0;  // largest per-step torque change from the release to the end of the blend
  double gap = 0.0;       // |tau after the blend - the hold torque before the release|, largest joint
};

Handover analyse(const Launched& l, std::size_t blend_steps) {
  Handover h;
  const json& plant = l.summary["plant"];
  const json& episodes = plant["hold_episodes"];
  if (!episodes.is_array() || episodes.empty()) return h;
  h.last_commanded = episodes[0]["last_commanded_step"].get<std::uint64_t>();
  h.engaged = episodes[0]["engaged_step"].get<std::uint64_t>();
  h.released = episodes[0]["released_step"].get<std::uint64_t>();
  const PlantLog log = read_plant_log(l.dir + "/plant.csv", 2);
  // From 0.5 s (the start-up transient) to the kill.
  h.natural = largest_step(log, 250, h.last_commanded);
  // Up to the next hold, if the plant held again within the blend (a stall of the machine longer than
  // hold_after periods, which realtime on a shared VM sees): engaging a hold is a jump by design.
  std::size_t end = h.released + blend_steps + 2;
  if (episodes.size() > 1) end = std::min<std::size_t>(end, episodes[1]["engaged_step"].get<std::size_t>());
  h.handover = largest_step(log, h.released, end);
  const std::size_t after = std::min(log.tau.size() - 1, h.released + blend_steps + 1);
  for (std::size_t j = 0; j < 2; ++j)
    h.gap = std::max(h.gap, std::abs(log.tau[after][j] - log.tau[h.released - 1][j]));
  return h;
}

TEST(Faults, KilledControllerHoldsThenTheRestartedOneTakesOverBumplessly) {
  constexpr std::size_t kBlend = 100;
  const Launched l = launch("controller_kill", controller_kill_scenario(kBlend), 60);
  // The plant held: the run went on and the take-over worked, but a held run is not a success.
  ASSERT_EQ(l.exit, 1) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  EXPECT_FALSE(s["success"].get<bool>()) << s.dump(1);
  const std::uint64_t missed = s["plant"]["missed_periods"].get<std::uint64_t>();
  EXPECT_GE(missed, 1u);  // hold_after (1 here) periods before the hold
  EXPECT_EQ(s["failure"],
            "lockstep: the plant stepped " + std::to_string(missed) + " time" + (missed == 1 ? "" : "s") +
                " without the step's command (its source was gone, or its command was refused); "
                "the plant's safe hold engaged 1 time (no valid command for hold_after periods)");
  ASSERT_EQ(s["faults"].size(), 1u);
  ASSERT_EQ(s["restarts"].size(), 1u) << s.dump(1);
  EXPECT_TRUE(s["restarts"][0]["restarted"].get<bool>());
  const Handover h = analyse(l, kBlend);
  ASSERT_GT(h.released, h.engaged) << "the hold was never released: " << s["plant"].dump();
  // The plant counts periods without a valid command from the last one answered (lockstep: a period is a
  // lockstep timeout): engaged at the hold_after-th missed period (one more for the step in flight).
  // hold_after is 1 and the controller is down for 2 steps, each a lockstep timeout (0.2 s) without a
  // command. Lockstep, so that the take-over is judged on the laws alone: in realtime on this VM the
  // machine's stalls (the plant holding again, commands applied a step late) put their own jumps into the
  // same window.
  EXPECT_LE(h.engaged - h.last_commanded, 2u);
  EXPECT_GE(h.engaged - h.last_commanded, 1u);
  EXPECT_GT(h.gap, 5.0) << "no torque gap to bridge: the test shows nothing";
  // The kill landed at its step, the restart at its own: the last command answered state 499, the restarted
  // controller answered state 502 at once.
  EXPECT_EQ(h.last_commanded, kKillStep - 1);
  EXPECT_EQ(h.released, kRestartStep);
  // No stall after the take-over: every lockstep timeout of the run lies between the last command of the
  // killed controller and the first of the restarted one (none before the kill, none after the release), and
  // the run never waited for discovery to drop the dead controller: that wait alone is the 10 s lease, and
  // the whole run takes about 0.5 s here (5.3 s beside a loaded build), the restart of a new process
  // included.
  EXPECT_EQ(s["plant"]["missed_periods"].get<std::uint64_t>(), h.released - h.last_commanded - 1)
      << s["plant"]["hold_episodes"].dump();
  EXPECT_EQ(s["plant"]["failed_writes"], 0);
  EXPECT_EQ(s["plant"]["rejoin_timeouts"], 0);
  EXPECT_LT(s["plant"]["wall_time_s"].get<double>(), 10.0);
  // Bumpless: over a blend of N steps the applied torque moves from the hold torque to the controller's in
  // steps of (tau_controller - tau_hold) / (N + 1), each law moving on by at most its own per-step change
  // meanwhile. |tau_controller - tau_hold| at the release is at most the gap measured across the blend plus
  // (N + 2) such changes, so no step exceeds (gap + (N + 2) natural) / (N + 1) + 2 natural.
  const double bound = (h.gap + (kBlend + 2) * h.natural) / (kBlend + 1) + 2.0 * h.natural;
  std::printf(
      "[ faults   ] hold engaged %llu periods after the last command, released at step %llu; torque "
      "gap across the take-over %.3f N m, largest step %.4f N m (bound %.4f, running controller %.4f)\n",
      static_cast<unsigned long long>(h.engaged - h.last_commanded),
      static_cast<unsigned long long>(h.released), h.gap, h.handover, bound, h.natural);
  EXPECT_LE(h.handover, bound);

  // The same without the blend: the jump is about the gap itself and above the bound a blend would meet for
  // this gap -- the check above tells a bumpless take-over from one that is not.
  const Launched u = launch("controller_kill_unblended", controller_kill_scenario(0), 61);
  ASSERT_EQ(u.exit, 1) << read_text(u.dir + "_in/launch.out");
  const Handover hu = analyse(u, 0);
  ASSERT_GT(hu.released, hu.engaged);
  std::printf("[ faults   ] without the blend: gap %.3f N m, largest step at the take-over %.4f N m\n",
              hu.gap, hu.handover);
  EXPECT_GT(hu.gap, 5.0);
  EXPECT_GT(hu.handover, 0.5 * hu.gap);
  EXPECT_GT(hu.handover, (hu.gap + (kBlend + 2) * hu.natural) / (kBlend + 1) + 2.0 * hu.natural);
}

// A lockstep fault lands at exactly its step, however fast the loop runs and however loaded the machine is:
// the plant pauses before the step and the launcher acts there. Before, the launcher killed once it happened
// to see the plant's time pass `at` in a status sample (a 4 s run could end before it saw one: no kill at
// all), so where the kill landed, and the run, depended on timing. The same run twice, the second beside two
// busy loops (both CPUs taken), gives the same plant.csv byte for byte.
TEST(Faults, LockstepKillLandsAtItsStepAndRepeatsBitForBit) {
  const Launched a = launch("kill_repeat_a", controller_kill_scenario(100), 66);
  Launched b;
  {
    std::vector<std::unique_ptr<ChildProcess>> busy;
    for (int i = 0; i < 2; ++i)
      busy.push_back(std::make_unique<ChildProcess>(
          "/bin/sh", std::vector<std::string>{"-c", "while :; do :; done"}, "/dev/null"));
    b = launch("kill_repeat_b", controller_kill_scenario(100), 67);
  }
  for (const Launched* l : std::vector<const Launched*>{&a, &b}) {
    ASSERT_EQ(l->exit, 1) << read_text(l->dir + "_in/launch.out");  // held: not a success
    const json& s = l->summary;
    ASSERT_EQ(s["faults"].size(), 1u) << s.dump(1);
    EXPECT_EQ(s["faults"][0]["step"], kKillStep);
    EXPECT_DOUBLE_EQ(s["faults"][0]["sim_time"].get<double>(), 1.0);
    ASSERT_EQ(s["restarts"].size(), 1u) << s.dump(1);
    const json& p = s["plant"];
    EXPECT_EQ(p["steps"], 2000);
    EXPECT_EQ(p["step_pauses"], 2);  // before the kill's step and before the restart's
    EXPECT_EQ(p["rejoin_timeouts"], 0);
    ASSERT_EQ(p["hold_episodes"].size(), 1u) << p["hold_episodes"].dump();
    EXPECT_EQ(p["hold_episodes"][0]["last_commanded_step"], kKillStep - 1);
    EXPECT_EQ(p["hold_episodes"][0]["released_step"], kRestartStep);
    EXPECT_EQ(p["missed_periods"], kRestartStep - kKillStep);  // the steps without a controller
  }
  EXPECT_EQ(a.summary["plant"]["hold_episodes"], b.summary["plant"]["hold_episodes"]);
  const std::string plant_a = read_text(a.dir + "/plant.csv"), plant_b = read_text(b.dir + "/plant.csv");
  EXPECT_GT(plant_a.size(), 2000u * 10);
  EXPECT_TRUE(plant_a == plant_b) << "plant.csv differs between two runs of the same lockstep fault scenario";
  std::printf("[ faults   ] two runs (the second under load): plant wall %.2f s and %.2f s, plant.csv %s\n",
              a.summary["plant"]["wall_time_s"].get<double>(),
              b.summary["plant"]["wall_time_s"].get<double>(),
              plant_a == plant_b ? "identical" : "DIFFERENT");
}

TEST(Faults, KilledEstimatorLeavesControlOnTheLastEstimate) {
  const Launched l = launch("estimator_kill", R"(name: estimator_kill
robot: thesis2link
dt: 0.002
duration: 4
mode: lockstep
seed: 4
controller:
  controllers:
    - name: stct
      type: self_tuning_computed_torque
      params: {kv: 40, kp: 400, unknown_links: 1, initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
estimator: {every: 10}
supervise: {tolerate: [estimator]}
faults:
  - {kill: estimator, at: 1.502}
)",
                            62);
  ASSERT_EQ(l.exit, 0) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(1);
  // Every step answered by the controller in time: it did not wait for estimates that were not coming.
  EXPECT_EQ(s["plant"]["commands_applied"], 2000);
  EXPECT_EQ(s["plant"]["missed_periods"], 0);
  EXPECT_EQ(s["plant"]["hold_engagements"], 0);
  EXPECT_TRUE(s["tracking"]["finite"].get<bool>());
  ASSERT_EQ(s["lost"].size(), 1u) << s.dump(1);
  EXPECT_EQ(s["lost"][0]["node"], "estimator");
  // The kill lands at step 751 exactly (the plant paused there, state 751 not yet out). The launcher told
  // the controller so (controller.yaml estimator_stop_step: 751): from step 751 on it neither waits for nor
  // applies an estimate, and goes on with the one it has, in every run. (Before, it waited 0.1 s of wall
  // time for each missing estimate and gave up after three: one run in ten counted a fourth "timeout" for
  // an estimate that was only late under load, and one lost the estimate stamped 750, which it would apply
  // at step 751, to the kill: two results from one scenario.)
  EXPECT_EQ(s["faults"][0]["step"], 751);
  const std::string log = read_text(l.dir + "/logs/controller.log");
  EXPECT_NE(log.find("step 751: the estimator is stopped before step 751 (a scenario fault): going on with "
                     "the last estimate without waiting for new ones"),
            std::string::npos)
      << log.substr(0, 4000);
  const json controller = json::parse(log.substr(log.rfind("\n{") + 1), nullptr, false);
  ASSERT_TRUE(controller.is_object()) << log;
  EXPECT_EQ(controller["estimate_timeouts"], 0);
  EXPECT_EQ(controller["slow_estimates"], 0);
  EXPECT_FALSE(controller["timing_dependent"].get<bool>());
  EXPECT_FALSE(s["timing_dependent"].get<bool>()) << s.dump(1);
  // The estimates applied at steps 1 ... 741: stamped 0, 10, ..., 740 (a stamp k_e applies from k_e + 1 on).
  // Stamp 750 would apply from step 751: the estimator published it before the kill (the launcher waits for
  // it), but whether it reached the controller then is timing, so it is dropped if it did.
  EXPECT_EQ(controller["estimates"], 75);
  const std::uint64_t late = controller["dropped"].value("estimate_after_estimator_stop", 0);
  EXPECT_LE(late, 1u) << controller.dump(1);
}

// The pid of the launched node whose command line names `needle` (its run folder's file), or -1.
pid_t launched_node_pid(const std::string& program, const std::string& needle) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_text(entry.path().string() + "/cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(program) != std::string::npos && cmdline.find(needle) != std::string::npos)
      return static_cast<pid_t>(std::stol(pid));
  }
  return -1;
}

// A launched lockstep run whose controller is stopped (SIGSTOP) for a second, five lockstep timeouts, once
// the plant is well into the run, then continued: the plant waits for the same step while the controller
// is announced and running, so the run succeeds and is the undisturbed run, plant.csv byte for byte.
TEST(Faults, StoppedControllerInALaunchedLockstepRunIsWaitedFor) {
  const std::string text = R"(name: controller_stop
robot: thesis2link
dt: 0.002
duration: 20
mode: lockstep
seed: 9
plant: {noise: {type: uniform, q: 0.001, qd: 0.01}}
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.25, amplitude: 0.5, offset: 0.5}
)";
  const Launched clean = launch("controller_stop_clean", text, 68);
  ASSERT_EQ(clean.exit, 0) << read_text(clean.dir + "_in/launch.out");

  const std::string dir = "test_scratch/faults_controller_stop_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir + "_in");
  std::ofstream(dir + "_in/s.yaml") << text;
  ChildProcess ntv(
      "bin/ntv",
      {"launch", dir + "_in/s.yaml", "--run-dir", dir, "--domain", domain(69), "--no-plot", "--quiet"},
      dir + "_in/launch.out");
  // Well into the run: plant.csv (about 150 bytes a step, written in buffered blocks) past 1000 steps.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  pid_t controller = -1;
  while (std::chrono::steady_clock::now() < until && ntv.running()) {
    if (controller < 0) controller = launched_node_pid("controller_node", dir + "/controller.yaml");
    std::error_code ec;
    if (controller > 0 && fs::file_size(dir + "/plant.csv", ec) > 150000 && !ec) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_GT(controller, 0) << "no controller process found";
  ASSERT_EQ(::kill(controller, SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(::kill(controller, SIGCONT), 0);
  const int exit = ntv.wait_for(std::chrono::seconds(120));
  ASSERT_EQ(exit, 0) << read_text(dir + "_in/launch.out");
  const json s = read_json(dir + "/summary.json");
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(1);
  EXPECT_FALSE(s["timing_dependent"].get<bool>());
  const json& p = s["plant"];
  EXPECT_EQ(p["missed_periods"], 0);
  EXPECT_EQ(p["commands_applied"], 10000);
  EXPECT_GE(p["longest_wait_s"].get<double>(), 0.5) << "the stop did not fall into the run: " << p.dump();
  const std::string a = read_text(clean.dir + "/plant.csv"), b = read_text(dir + "/plant.csv");
  EXPECT_GT(a.size(), 10000u * 10);
  EXPECT_TRUE(a == b) << "plant.csv differs from the undisturbed run's";
  std::printf(
      "[ faults   ] controller stopped 1 s mid-run: the plant waited %.2f s at one step (%llu such "
      "steps); plant.csv %s\n",
      p["longest_wait_s"].get<double>(),
      static_cast<unsigned long long>(p["long_waits"].get<std::uint64_t>()),
      a == b ? "identical" : "DIFFERENT");
}

// Without the launcher (which stops the others at once), the controller notices by itself: the plant's state
// writer goes when discovery drops the killed process (its lease, Cyclone's default 10 s).
TEST(Faults, ControllerNoticesAKilledPlantAndSaysSo) {
  const std::string dir = "test_scratch/faults_plant_gone_" + std::to_string(::getpid());
  fs::create_directories(dir);
  const std::string d = domain(64);
  // Through a shell, for its log (stderr) in the same file as its summary.
  ChildProcess controller("/bin/sh",
                          {"-c", "exec bin/controller_node --domain " + d +
                                     " --controller pd_gravity --duration 600 --log-level info 2>&1"},
                          dir + "/controller.out");
  ChildProcess plant("bin/plant_node",
                     {"--domain", d, "--duration", "600", "--peers", "controller", "--state-readers",
                      "controller", "--command-writers", "controller", "--log-level", "warn"},
                     dir + "/plant.out");
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_TRUE(plant.running());
  plant.kill(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  const int code = controller.wait_for(std::chrono::seconds(30));
  const double noticed = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("[ faults   ] the controller stopped %.1f s after the plant was killed (exit %d)\n", noticed,
              code);
  EXPECT_NE(code, -1) << "the controller did not notice within 30 s";
  EXPECT_NE(code, 0) << "a run without its plant must end as a failure";
  const std::string out = read_text(dir + "/controller.out");
  EXPECT_NE(out.find("the plant is gone"), std::string::npos) << out;
}

TEST(Faults, KilledPlantIsNoticedAndReported) {
  const Launched l = launch("plant_kill", R"(name: plant_kill
robot: thesis2link
dt: 0.002
duration: 4
mode: lockstep
seed: 5
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
faults:
  - {kill: plant, at: 1.0}
)",
                            63);
  EXPECT_EQ(l.exit, 1);
  const json& s = l.summary;
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_EQ(s["failure"].get<std::string>(), "node 'plant' failed (killed by signal 9 (SIGKILL))")
      << s.dump(1);
  ASSERT_EQ(s["faults"].size(), 1u);
  EXPECT_EQ(s["faults"][0]["node"], "plant");
}

// The soak scenario (scenarios/soak.yaml: the full node set in lockstep, the adaptive law driving with two
// shadows, the estimator every 10 steps, the recorder, and the wire delaying, dropping and noising states and
// dropping commands) cut to 30 s of simulated time. The 30 min run is the same file without the override.
TEST(Faults, ShortSoakAnswersEveryStepAndLosesNothingOnReliableTopics) {
  constexpr std::uint64_t kSteps = 30000;  // 30 s at dt = 1 ms
  const Launched l =
      launch("soak", read_text(NTVARM_SCENARIOS_DIR "/soak.yaml"), 65, {"--set", "duration=30"});
  ASSERT_EQ(l.exit, 0) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(1);
  const json& plant = s["plant"];
  ASSERT_EQ(plant["steps"], kSteps);
  EXPECT_EQ(plant["commands_applied"], kSteps);  // no step without a valid command, none refused
  EXPECT_EQ(plant["missed_periods"], 0);         // no lockstep timeout
  EXPECT_EQ(plant["deadline_misses"], 0);
  EXPECT_EQ(plant["hold_engagements"], 0);
  EXPECT_EQ(s["rejected_commands"], 0);
  EXPECT_TRUE(s["tracking"]["finite"].get<bool>());

  // The impairments were on: the wire dropped states and commands (and held the last ones in their place).
  const json& relays = s["wire"]["relays"];
  ASSERT_EQ(relays.size(), 2u);
  for (const json& r : relays) EXPECT_GT(r["counts"]["dropped"].get<std::uint64_t>(), 0u) << r.dump();
  // The wire waited for its inputs rather than spinning: at most one round of its loop per input and one per
  // 100 ms idle timeout (it once spun in lockstep once its first status period had passed, ~50 rounds a
  // step).
  std::uint64_t inputs = 0;
  for (const json& r : relays) inputs += r["counts"]["received"].get<std::uint64_t>();
  const double wire_wall = s["wire"]["wall_time_s"].get<double>();
  EXPECT_LE(s["wire"]["wakeups"].get<double>(), static_cast<double>(inputs) + wire_wall / 0.1 + 100.0)
      << s["wire"].dump();

  // Reliable keep-all topics (states before and after the wire, commands before and after it, shadow
  // commands, estimates): every sample a node published reached the recorder.
  const json& d = s["delivery"];
  ASSERT_TRUE(d.is_object()) << s.dump(1);
  EXPECT_TRUE(d["complete"].get<bool>()) << d.dump(1);
  EXPECT_EQ(d["judged_topics"], 6) << d.dump(1);
  EXPECT_EQ(d["lost"], 0) << d.dump(1);
  EXPECT_EQ(d["extra"], 0) << d.dump(1);
  EXPECT_EQ(d["topics"]["ntvarm/joint_state"]["published"], kSteps + 1);  // state 0 and one per step
  // One estimate every 10 state-command pairs; the last pair (the final state's) may be missing, see below.
  const json estimator_summary = read_json(l.dir + "/estimator_summary.json");
  EXPECT_EQ(d["topics"]["ntvarm/parameter_estimate"]["published"], estimator_summary["estimates"]);
  EXPECT_GE(d["topics"]["ntvarm/parameter_estimate"]["published"].get<std::uint64_t>(), kSteps / 10);
  EXPECT_LE(d["topics"]["ntvarm/parameter_estimate"]["published"].get<std::uint64_t>(), kSteps / 10 + 1);

  // And to the nodes themselves, both on the controller's side of the wire. The final state (after the last
  // step) needs no answer, and it may reach a node after the node saw the plant finish and stopped: counts
  // that involve it may be one short, nothing else may.
  const json controller = read_json(l.dir + "/controller_summary.json");
  const json& estimator = estimator_summary;
  ASSERT_TRUE(controller.is_object() && estimator.is_object());
  const auto count = [](const json& j) { return j.get<std::uint64_t>(); };
  const std::uint64_t forwarded = count(relays[0]["counts"]["forwarded"]);  // states the wire let through
  EXPECT_EQ(forwarded, kSteps + 1);  // a dropped state is replaced by the last one held
  EXPECT_LE(count(controller["states"]), forwarded);
  EXPECT_GE(count(controller["states"]), forwarded - 1);
  EXPECT_EQ(controller["commands"], controller["states"]);  // one answer per state
  EXPECT_EQ(count(d["topics"]["ntvarm/shadow_command"]["published"]), 2 * count(controller["commands"]));
  EXPECT_EQ(controller["estimate_timeouts"], 0);
  EXPECT_LE(count(estimator["states"]), forwarded);
  EXPECT_GE(count(estimator["states"]), forwarded - 1);
  EXPECT_LE(count(estimator["commands"]), count(controller["commands"]));
  EXPECT_GE(count(estimator["commands"]) + 1, count(controller["commands"]));
}

}  // namespace
