// A dead observer never stalls the loop, in realtime or lockstep: kill -9 of the recorder or the estimator
// mid-run costs the plant at most a period, and kill -9 of the controller under supervision is a hold of a
// few periods, then a take-over that does not stall. (Loop writers are QosProfile::never_blocking: a reliable
// keep-all writer would wait for the dead reader's acknowledgments until discovery dropped it, 10 s.)
//
// On this shared 2-core VM a realtime run misses scattered periods under load whatever happens (single
// periods, measured with no fault at all); a stall is a run of consecutive missed periods, so that is what
// is bounded here, with the wall time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "launched_run.hpp"

namespace {

using nlohmann::json;
using ntvarm::testing::launch;
using ntvarm::testing::Launched;
using ntvarm::testing::read_text;

// The longest run of consecutive missed periods at steps in [from, to), from the plant's missed-period
// windows ([step, start ns, end ns] each).
std::uint64_t longest_missed_run(const json& plant, std::uint64_t from = 0, std::uint64_t to = ~0ull) {
  std::uint64_t best = 0, run = 0, previous = 0;
  for (const json& w : plant["missed_period_windows"]) {
    const std::uint64_t k = w[0].get<std::uint64_t>();
    if (k < from || k >= to) continue;
    run = run > 0 && k == previous + 1 ? run + 1 : 1;
    best = std::max(best, run);
    previous = k;
  }
  return best;
}

// What the stall looked like before (issue 19): 6-11 s of extra wall time, 45-98 failed writes of ~98 ms.
constexpr std::uint64_t kMaxMissedRun = 20;  // a Franka-style bound: 20 late periods in a row stop an arm
constexpr double kWallSlackS = 1.0;          // start-up and the final period; a stall costs >= 6 s

std::string scenario(const std::string& name, const std::string& mode, const std::string& controller,
                     const std::string& rest) {
  return "name: " + name + "\nrobot: thesis2link\ndt: 0.002\nduration: 6\nmode: " + mode +
         "\nseed: 7\nplant: {hold_after: 50}\ncontroller:\n  controllers:\n    - " + controller +
         "\n  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n" + rest;
}

const char* kPd = "{name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}";
const char* kStct =
    "{name: stct, type: self_tuning_computed_torque, params: {kv: 40, kp: 400, unknown_links: 1, "
    "initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}}";
const char* kKillRecorder =
    "recorder: {compression: zstd}\nsupervise: {tolerate: [recorder]}\nfaults:\n  - {kill: recorder, at: "
    "2.0}\n";
const char* kKillEstimator =
    "estimator: {every: 10}\nrecorder: {compression: zstd}\nsupervise: {tolerate: [estimator]}\n"
    "faults:\n  - {kill: estimator, at: 2.0}\n";

void report(const char* what, const Launched& l) {
  const json& p = l.summary["plant"];
  std::printf(
      "[ faults   ] %s: plant wall %.2f s for 6 s simulated, missed periods %llu (longest run %llu), "
      "failed writes %llu, holds %llu\n",
      what, p["wall_time_s"].get<double>(), p["missed_periods"].get<unsigned long long>(),
      static_cast<unsigned long long>(longest_missed_run(p)), p["failed_writes"].get<unsigned long long>(),
      p["hold_engagements"].get<unsigned long long>());
}

void expect_no_stall(const Launched& l, const std::string& lost) {
  ASSERT_TRUE(l.summary.is_object()) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  const json& p = s["plant"];
  ASSERT_EQ(s["lost"].size(), 1u) << s.dump(1);
  EXPECT_EQ(s["lost"][0]["node"], lost);
  EXPECT_EQ(p["steps"], 3000);
  EXPECT_EQ(p["failed_writes"], 0);
  EXPECT_LE(longest_missed_run(p), kMaxMissedRun);
}

TEST(DeadObservers, KilledRecorderCostsTheRealtimeLoopNoStall) {
  const Launched l = launch("rt_recorder", scenario("rt_recorder", "realtime", kPd, kKillRecorder), 70);
  report("realtime, recorder killed at 2 s", l);
  expect_no_stall(l, "recorder");
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
}

TEST(DeadObservers, KilledRecorderCostsTheLockstepLoopNoStall) {
  const Launched l = launch("ls_recorder", scenario("ls_recorder", "lockstep", kPd, kKillRecorder), 71);
  report("lockstep, recorder killed at 2 s", l);
  expect_no_stall(l, "recorder");
  ASSERT_EQ(l.exit, 0) << read_text(l.dir + "_in/launch.out");
  EXPECT_TRUE(l.summary["success"].get<bool>()) << l.summary["failure"];
  EXPECT_EQ(l.summary["plant"]["missed_periods"], 0);  // not one lockstep timeout
  // A lockstep step here takes ~0.2 ms (3000 in < 1 s); the stall made it 10 s and more.
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0);
}

TEST(DeadObservers, KilledEstimatorCostsTheRealtimeLoopNoStall) {
  const Launched l = launch("rt_estimator", scenario("rt_estimator", "realtime", kStct, kKillEstimator), 72);
  report("realtime, estimator killed at 2 s", l);
  expect_no_stall(l, "estimator");
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
}

// The controller is a loop peer: killed, the plant holds after hold_after periods (detected within
// hold_after * dt), the launcher restarts it, it takes over from the hold, and the loop runs on at its
// period. A held run is not a success.
TEST(DeadObservers, KilledControllerHoldsAndTheRestartDoesNotStallTheRealtimeLoop) {
  const std::string text =
      "name: rt_controller\nrobot: thesis2link\ndt: 0.002\nduration: 6\nmode: realtime\n"
      "seed: 8\nplant: {hold_after: 5}\ncontroller:\n  controllers:\n    - " +
      std::string(kPd) +
      "\n  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n"
      "recorder: {compression: zstd}\nsupervise: {restart: [controller]}\n"
      "faults:\n  - {kill: controller, at: 2.0}\n";
  const Launched l = launch("rt_controller", text, 73);
  ASSERT_TRUE(l.summary.is_object()) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  const json& p = s["plant"];
  report("realtime, controller killed at 2 s and restarted", l);
  EXPECT_EQ(l.exit, 1);
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_NE(s["failure"].get<std::string>().find("the plant's safe hold engaged"), std::string::npos)
      << s["failure"];
  ASSERT_EQ(s["restarts"].size(), 1u) << s.dump(1);
  ASSERT_GE(p["hold_episodes"].size(), 1u);
  const json& hold = p["hold_episodes"][0];
  const auto engaged = hold["engaged_step"].get<std::uint64_t>();
  const auto last = hold["last_commanded_step"].get<std::uint64_t>();
  const auto released = hold["released_step"].get<std::uint64_t>();
  std::printf(
      "[ faults   ] hold engaged %llu periods after the last command, released %llu periods later "
      "(%.0f ms: the restart); restart at %.3f s of wall time\n",
      static_cast<unsigned long long>(engaged - last), static_cast<unsigned long long>(released - engaged),
      (released - engaged) * 2.0, s["restarts"][0]["wall_s"].get<double>());
  EXPECT_EQ(engaged - last, 5u);  // detected at hold_after periods without a command
  ASSERT_GT(released, engaged) << "the restarted controller never took over";
  EXPECT_EQ(p["steps"], 3000);
  EXPECT_EQ(p["failed_writes"], 0);
  EXPECT_LE(p["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
  // After the take-over the loop keeps its period: no stall on the dead controller's reader.
  EXPECT_LE(longest_missed_run(p, released), kMaxMissedRun);
}

}  // namespace
