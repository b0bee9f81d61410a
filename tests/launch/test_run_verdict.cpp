// A run succeeds only when it went right, not merely when its nodes ended well (launch/run_verdict.hpp).
// The oracle is the definition itself, case by case: each failing run names every reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ntvarm/launch/run_verdict.hpp"

namespace ntvarm::launch {
namespace {

using nlohmann::json;

Scenario scenario(const std::string& trajectory = "{type: sine, frequency: 0.5}") {
  const std::string text =
      "name: t\nrobot: thesis2link\ndt: 0.002\nduration: 2\ncontroller:\n  controllers:\n"
      "    - {name: pd, type: pd_gravity, params: {kp: 100, kv: 20}}\n  trajectory: " +
      trajectory + "\n";
  return parse_scenario(YAML::Load(text), "s.yaml", ".");
}

json plant(std::uint64_t steps = 1000) {
  return {
      {"steps", steps},
      {"hold_engagements", 0},
      {"rejected",
       {{"bad_size", 0}, {"not_finite", 0}, {"out_of_limits", 0}, {"wrong_source", 0}, {"wrong_step", 0}}}};
}

TrackingMetrics metrics() {
  TrackingMetrics m;
  m.max_abs_error = {0.01, 0.02};
  m.rms_error = {0.005, 0.01};
  m.torque_rms = {10, 5};
  m.max_abs_torque = {50, 20};
  for (int k = 0; k <= 1000; ++k) {
    m.steps.push_back(static_cast<std::uint64_t>(k));
    m.times.push_back(k * 0.002);
  }
  return m;
}

TEST(RunVerdict, ACompleteFiniteRunWithoutHoldOrRejectionSucceeds) {
  EXPECT_EQ(run_failure(scenario(), metrics(), "", plant()), "");
  // Commands of other sources (a rogue, a switched-off controller) are the plant's business, not a failure.
  json p = plant();
  p["rejected"]["wrong_source"] = 7;
  p["rejected"]["wrong_step"] = 2;
  EXPECT_EQ(run_failure(scenario(), metrics(), "", p), "");
}

TEST(RunVerdict, EachWayOfGoingWrongIsNamed) {
  EXPECT_EQ(run_failure(scenario(), metrics(), "", plant(94)),
            "the run did not complete: the plant ran 94 of 1000 steps");
  json held = plant();
  held["hold_engagements"] = 2;
  EXPECT_EQ(run_failure(scenario(), metrics(), "", held),
            "the plant's safe hold engaged 2 times (no valid command for hold_after periods)");
  json missed = plant();
  missed["missed_periods"] = 3;
  EXPECT_EQ(run_failure(scenario(), metrics(), "", missed),
            "lockstep: the plant stepped 3 times without the step's command (its source was gone, or its "
            "command was refused)");
  json stopped = plant(500);
  stopped["lockstep_failure"] =
      "no command for step 500: its source 'controller' is gone: it announced FAILED";
  EXPECT_EQ(
      run_failure(scenario(), metrics(), "", stopped),
      "lockstep: no command for step 500: its source 'controller' is gone: it announced FAILED; the run "
      "did not complete: the plant ran 500 of 1000 steps");
  Scenario realtime = scenario();
  realtime.lockstep = false;
  EXPECT_EQ(run_failure(realtime, metrics(), "", missed), "");  // realtime: a missed period is the timing's
  json rejected = plant();
  rejected["rejected"]["out_of_limits"] = 3;
  rejected["rejected"]["not_finite"] = 1;
  EXPECT_EQ(run_failure(scenario(), metrics(), "", rejected),
            "4 commands of the active source rejected (not_finite 1, out_of_limits 3)");
  TrackingMetrics diverged = metrics();
  diverged.finite = false;
  diverged.max_abs_error = {std::numeric_limits<double>::infinity(), 0.0};
  EXPECT_EQ(run_failure(scenario(), diverged, "", plant()),
            "the state or the applied torque became non-finite; the tracking metrics are not finite");
  EXPECT_EQ(run_failure(scenario(), std::nullopt, "plant.csv: empty plant log", nullptr),
            "the plant wrote no summary; no tracking metrics: plant.csv: empty plant log");
}

// Lockstep computes what its inputs determine unless a wait ended without its sample: the plant's lockstep
// timeout (the step taken with the previous torque, or the hold) or the controller going on without an
// estimate. Realtime always depends on the timing.
TEST(RunVerdict, ALockstepRunIsTimingDependentWhenThePlantMissedAPeriod) {
  const Scenario lockstep = scenario();
  const json controller = {{"timing_dependent", false}};
  json p = plant();
  p["missed_periods"] = 0;
  EXPECT_FALSE(run_timing_dependent(lockstep, p, controller));
  p["missed_periods"] = 3;
  EXPECT_TRUE(run_timing_dependent(lockstep, p, controller));
  p["missed_periods"] = 0;
  EXPECT_TRUE(run_timing_dependent(lockstep, p, {{"timing_dependent", true}}));
  EXPECT_TRUE(run_timing_dependent(lockstep, nullptr, controller));  // no summary: nothing vouches for it
  Scenario realtime = lockstep;
  realtime.lockstep = false;
  EXPECT_TRUE(run_timing_dependent(realtime, p, controller));
}

// The scenario parser refuses a reference that is not finite; a run folder's reference is still judged, for
// what reaches the verdict by another way (an experiment's generated document, an old run).
TEST(RunVerdict, ANonFiniteReferenceFails) {
  Scenario s = scenario();
  s.controller.trajectory = {SineProfile{1e308, 1.0, 1.0}};
  EXPECT_EQ(run_failure(s, metrics(), "", plant()).rfind("the reference is not finite at t = 0 s", 0), 0u)
      << run_failure(s, metrics(), "", plant());
}

}  // namespace
}  // namespace ntvarm::launch
