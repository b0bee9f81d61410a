// A dead observer never stalls the loop, in realtime or lockstep: kill -9 of the recorder or the estimator
// mid-run costs the plant no period, and kill -9 of the controller under supervision is a hold of a few
// periods, then a take-over that does not stall. (Loop writers are QosProfile::never_blocking: a reliable
// keep-all writer would wait for the dead reader's acknowledgments until discovery dropped it, 10 s.)
//
// The realtime runs use `scheduling: {priority: 70}` (the loop at SCHED_FIFO, as a realtime run is meant to
// be run). Time-shared, the controller competes with every other process on this 2-core VM and misses
// 400-3800 periods in 10 s under the other helpers' builds, with a kill or without one alike; at SCHED_FIFO
// the same runs, with and without a kill, with two extra busy loops, miss 0
// (docs/results/faults-2026-12-21.md). So the bound on missed periods is on all of them, the kill's and the
// machine's together. Without SCHED_FIFO (a container that refuses it) the realtime cases report skipped.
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

// Missed periods at steps in [from, to).
std::uint64_t missed_between(const json& plant, std::uint64_t from, std::uint64_t to = ~0ull) {
  std::uint64_t n = 0;
  for (const json& w : plant["missed_period_windows"]) {
    const std::uint64_t k = w[0].get<std::uint64_t>();
    n += k >= from && k < to ? 1 : 0;
  }
  return n;
}

// What the stall looked like before (issue 19): 407 missed periods, 6-11 s of extra wall time, 45-98 failed
// writes of ~98 ms.
constexpr std::uint64_t kMaxMissed = 20;  // the bound; Franka stops after 20 late periods in a row
constexpr double kWallSlackS = 1.0;       // start-up and the final period; a stall costs >= 6 s
constexpr int kLoopPriority = 70;         // the plant runs at it + 2
constexpr int kLockstepFifo = 60;         // the launcher (chrt) and what it starts, below a realtime loop

// 1 kHz, the observer killed at 1 s: 5000 samples to the dead reader, enough for a keep-all writer's
// unacknowledged bytes to pass Cyclone's high-water mark and block. Checked: with never_blocking made
// keep-all, the realtime runs took 13.6 s of wall time with 76 missed periods and 76 failed writes, the
// lockstep ones had 28-44 failed writes, and the controller's case 15.6 s and 97 failed writes.
std::string scenario(const std::string& name, const std::string& mode, const std::string& controller,
                     const std::string& rest) {
  const std::string scheduling =
      mode == "realtime" ? "scheduling: {priority: " + std::to_string(kLoopPriority) + "}\n" : "";
  return "name: " + name + "\nrobot: thesis2link\ndt: 0.001\nduration: 6\nmode: " + mode +
         "\nseed: 7\nplant: {hold_after: 50}\ncontroller:\n  controllers:\n    - " + controller +
         "\n  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n" + scheduling + rest;
}

const char* kPd = "{name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}";
const char* kStct =
    "{name: stct, type: self_tuning_computed_torque, params: {kv: 40, kp: 400, unknown_links: 1, "
    "initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}}";
const char* kKillRecorder =
    "recorder: {compression: zstd}\nsupervise: {tolerate: [recorder]}\nfaults:\n  - {kill: recorder, at: "
    "1.0}\n";
const char* kKillEstimator =
    "estimator: {every: 10}\nrecorder: {compression: zstd}\nsupervise: {tolerate: [estimator]}\n"
    "faults:\n  - {kill: estimator, at: 1.0}\n";

void report(const char* what, const Launched& l) {
  const json& p = l.summary["plant"];
  std::printf(
      "[ faults   ] %s: plant wall %.2f s for 6 s simulated, missed periods %llu (longest run %llu), "
      "failed writes %llu, holds %llu\n",
      what, p["wall_time_s"].get<double>(), p["missed_periods"].get<unsigned long long>(),
      static_cast<unsigned long long>(longest_missed_run(p)), p["failed_writes"].get<unsigned long long>(),
      p["hold_engagements"].get<unsigned long long>());
}

// True when the loop ran at SCHED_FIFO; a realtime bound on missed periods means nothing time-shared.
bool loop_at_fifo(const Launched& l) {
  return l.summary.is_object() && l.summary["plant"]["fifo_priority"] == kLoopPriority + 2;
}

std::string why_not_fifo(const Launched& l) {
  return "the loop did not get SCHED_FIFO (plant fifo_priority " +
         (l.summary.is_object() ? l.summary["plant"]["fifo_priority"].dump() : std::string("-")) +
         "): its missed periods would be the machine's scheduler's";
}

void expect_no_stall(const Launched& l, const std::string& lost) {
  ASSERT_TRUE(l.summary.is_object()) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  const json& p = s["plant"];
  ASSERT_EQ(s["lost"].size(), 1u) << s.dump(1);
  EXPECT_EQ(s["lost"][0]["node"], lost);
  EXPECT_EQ(p["steps"], 6000);
  EXPECT_EQ(p["failed_writes"], 0);
  EXPECT_EQ(p["hold_engagements"], 0);
  EXPECT_LE(p["missed_periods"].get<std::uint64_t>(), kMaxMissed) << p["missed_period_windows"].dump();
  ASSERT_EQ(l.exit, 0) << read_text(l.dir + "_in/launch.out");
  EXPECT_TRUE(s["success"].get<bool>()) << s["failure"];
}

TEST(DeadObservers, KilledRecorderCostsTheRealtimeLoopNoStall) {
  const Launched l = launch("rt_recorder", scenario("rt_recorder", "realtime", kPd, kKillRecorder), 70);
  report("realtime, recorder killed at 1 s", l);
  if (!loop_at_fifo(l)) GTEST_SKIP() << why_not_fifo(l);
  expect_no_stall(l, "recorder");
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
}

TEST(DeadObservers, KilledRecorderCostsTheLockstepLoopNoStall) {
  if (!ntvarm::testing::fifo_allowed(kLockstepFifo)) GTEST_SKIP() << "SCHED_FIFO refused here (chrt -f)";
  const Launched l =
      launch("ls_recorder", scenario("ls_recorder", "lockstep", kPd, kKillRecorder), 71, {}, kLockstepFifo);
  report("lockstep, recorder killed at 1 s", l);
  expect_no_stall(l, "recorder");
  EXPECT_EQ(l.summary["plant"]["missed_periods"], 0);  // not one lockstep timeout
  // The nodes at SCHED_FIFO: 6000 steps in 0.7-0.9 s, with the kill or without (time-shared under this VM's
  // load a 3000-step run took 0.9-9.7 s, with the kill or without). Lockstep keeps at least real time.
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0);
}

TEST(DeadObservers, KilledEstimatorCostsTheRealtimeLoopNoStall) {
  const Launched l = launch("rt_estimator", scenario("rt_estimator", "realtime", kStct, kKillEstimator), 72);
  report("realtime, estimator killed at 1 s", l);
  if (!loop_at_fifo(l)) GTEST_SKIP() << why_not_fifo(l);
  expect_no_stall(l, "estimator");
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
}

// In lockstep the controller waits for each estimate it is due (every 10 steps): killed, the estimator costs
// no wait (the launcher tells the controller its fault step, from which it goes on with its last estimate),
// never a lockstep timeout of the plant. A wait on the dead reader until discovery dropped it would add the
// lease, 10 s.
TEST(DeadObservers, KilledEstimatorCostsTheLockstepLoopNoStall) {
  if (!ntvarm::testing::fifo_allowed(kLockstepFifo)) GTEST_SKIP() << "SCHED_FIFO refused here (chrt -f)";
  const Launched l = launch("ls_estimator", scenario("ls_estimator", "lockstep", kStct, kKillEstimator), 74,
                            {}, kLockstepFifo);
  report("lockstep, estimator killed at 1 s", l);
  expect_no_stall(l, "estimator");
  EXPECT_EQ(l.summary["plant"]["missed_periods"], 0);
  // Lockstep keeps at least real time.
  EXPECT_LE(l.summary["plant"]["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
}

// The controller is a loop peer: killed, the plant holds after hold_after periods (detected within
// hold_after * dt = 10 ms), the launcher restarts it, it takes over from the hold, and the loop runs on at
// its period. A held run is not a success. The launcher, and so the restarted controller until it raises
// itself to the loop's priority, run at SCHED_FIFO kLockstepFifo (below the loop): time-shared, the restart
// waited for the CPU behind every other process (beside a second test's realtime loop on this loaded VM,
// 373 ms from spawn to the new controller's first log line, 140-240 periods from hold to take-over), which
// is the machine's scheduler, not the restart; at FIFO the same pairing plus a busy loop gave 52-54.
TEST(DeadObservers, KilledControllerHoldsAndTheRestartDoesNotStallTheRealtimeLoop) {
  const std::string text =
      "name: rt_controller\nrobot: thesis2link\ndt: 0.002\nduration: 6\nmode: realtime\n"
      "seed: 8\nplant: {hold_after: 5}\ncontroller:\n  controllers:\n    - " +
      std::string(kPd) +
      "\n  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n"
      "recorder: {compression: zstd}\nscheduling: {priority: " +
      std::to_string(kLoopPriority) +
      "}\nsupervise: {restart: [controller]}\n"
      "faults:\n  - {kill: controller, at: 2.0}\n";
  if (!ntvarm::testing::fifo_allowed(kLockstepFifo)) GTEST_SKIP() << "SCHED_FIFO refused here (chrt -f)";
  const Launched l = launch("rt_controller", text, 73, {}, kLockstepFifo);
  ASSERT_TRUE(l.summary.is_object()) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  const json& p = s["plant"];
  report("realtime, controller killed at 2 s and restarted", l);
  if (!loop_at_fifo(l)) GTEST_SKIP() << why_not_fifo(l);
  EXPECT_EQ(l.exit, 1);
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_NE(s["failure"].get<std::string>().find("the plant's safe hold engaged"), std::string::npos)
      << s["failure"];
  ASSERT_EQ(s["restarts"].size(), 1u) << s.dump(1);
  ASSERT_EQ(p["hold_episodes"].size(), 1u) << p["hold_episodes"].dump();
  const json& hold = p["hold_episodes"][0];
  const auto engaged = hold["engaged_step"].get<std::uint64_t>();
  const auto last = hold["last_commanded_step"].get<std::uint64_t>();
  const auto released = hold["released_step"].get<std::uint64_t>();
  const std::uint64_t before = missed_between(p, 0, last + 1), after = missed_between(p, released);
  std::printf(
      "[ faults   ] hold engaged %llu periods after the last command, released %llu periods later "
      "(%.0f ms: the restart, at %.3f s of wall time); missed periods before the kill %llu, after the "
      "take-over %llu\n",
      static_cast<unsigned long long>(engaged - last), static_cast<unsigned long long>(released - engaged),
      (released - engaged) * 2.0, s["restarts"][0]["wall_s"].get<double>(),
      static_cast<unsigned long long>(before), static_cast<unsigned long long>(after));
  EXPECT_EQ(engaged - last, 5u);  // detected at hold_after periods without a command
  ASSERT_GT(released, engaged) << "the restarted controller never took over";
  // The restart is a new process that discovers the plant and answers: 52-54 periods measured at FIFO
  // (104-108 ms) beside a second realtime loop and a busy loop. 0.5 s bounds it; the lease stall of issue 19
  // was 10 s.
  EXPECT_LE(released - engaged, 250u);
  EXPECT_EQ(p["steps"], 3000);
  EXPECT_EQ(p["failed_writes"], 0);
  EXPECT_LE(p["wall_time_s"].get<double>(), 6.0 + kWallSlackS);
  // The missed periods are the kill's (from the last command to the take-over); after the take-over the loop
  // keeps its period: no stall on the dead controller's reader (measured: 0 before the kill, 0 after).
  EXPECT_LE(before, kMaxMissed);
  EXPECT_LE(after, kMaxMissed) << p["missed_period_windows"].dump();
  EXPECT_LE(p["missed_periods"].get<std::uint64_t>(), (released - last - 1) + kMaxMissed);
}

}  // namespace
