// The lockstep plant waits for a late command while its source lives, and fails the run, naming the source
// and the step, only when the source is gone or after lockstep_wait_limit (plant_node against a PD peer in
// another process, loopback, a private domain). The controller is stopped (SIGSTOP) or killed (SIGKILL) once
// the plant's status shows it past step 1000.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "../support/child_process.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm {
namespace {

using nlohmann::json;
using testing::ChildProcess;
namespace tp = transport;
using Clock = std::chrono::steady_clock;

// The peer is stopped or killed once the plant's status says it reached this step. The plant may by then
// hold the step's state without its command, so a run that fails for that reason ends at this step or later.
constexpr std::uint64_t kDisturbAt = 1000;

// The plant's PlantStatus (every 100 steps), read in this process to know when to disturb the peer.
class PlantSteps {
 public:
  explicit PlantSteps(std::uint32_t domain)
      : participant_(tp::Domain(domain, tp::loopback_config())),
        topic_(participant_),
        reader_(participant_, topic_, tp::QosProfile::keep_all()) {}
  // Whether the plant reported a step at or past `step` within `timeout`.
  bool wait_past(std::uint64_t step, std::chrono::seconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      reader_.take_each(
          [&](const msg::PlantStatus& s, const tp::SampleInfo&) { last_ = std::max(last_, s.step); });
      if (last_ >= step) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }

 private:
  tp::Participant participant_;
  tp::Topic<msg::PlantStatus> topic_;
  tp::Reader<msg::PlantStatus> reader_;
  std::uint64_t last_ = 0;
};

enum class Disturb { none, stop_then_continue, kill, stop_for_good };

struct PlantRun {
  json summary;
  std::string plant_csv;
  double wall_s = 0.0;  // from the disturbance to the plant's end
};

PlantRun run_plant(const std::string& name, Disturb disturb, const std::string& duration = "6",
                   const std::vector<std::string>& extra = {}) {
  const std::string dir = testing::scratch_dir("lockstep_wait_" + name);
  const std::uint32_t domain = tp::test_domain_id();
  PlantSteps steps(domain);
  // Noise on the published state, seeded: the same seed must give the same plant.csv.
  std::vector<std::string> pa{"--domain",
                              std::to_string(domain),
                              "--duration",
                              duration,
                              "--q0",
                              "0.1,0.2",
                              "--noise-type",
                              "uniform",
                              "--noise-q",
                              "0.001",
                              "--noise-qd",
                              "0.01",
                              "--seed",
                              "7",
                              "--peers",
                              "pd_peer",
                              "--state-readers",
                              "pd_peer",
                              "--command-writers",
                              "pd_peer",
                              "--source",
                              "pd_peer",
                              "--log",
                              dir + "/plant.csv",
                              "--summary",
                              dir + "/summary.json",
                              "--log-level",
                              "warn"};
  pa.insert(pa.end(), extra.begin(), extra.end());
  ChildProcess plant("bin/plant_node", pa, dir + "/plant.out");
  ChildProcess peer(
      "bin/ntvarm_pd_peer",
      {"--domain", std::to_string(domain), "--setpoint", "0.4,0.3", "--command-readers", "plant"},
      dir + "/peer.out");
  PlantRun r;
  auto disturbed = Clock::now();
  if (disturb != Disturb::none) {
    EXPECT_TRUE(steps.wait_past(kDisturbAt, std::chrono::seconds(60)))
        << "the plant did not reach step " << kDisturbAt;
    disturbed = Clock::now();
    if (disturb == Disturb::kill) {
      peer.kill(SIGKILL);
    } else {
      peer.kill(SIGSTOP);
      if (disturb == Disturb::stop_then_continue) {
        std::this_thread::sleep_for(std::chrono::seconds(1));  // five lockstep timeouts of 0.2 s
        peer.kill(SIGCONT);
      }
    }
  }
  EXPECT_EQ(plant.wait_for(std::chrono::seconds(90)), 0) << "plant_node failed, see " << dir;
  r.wall_s = std::chrono::duration<double>(Clock::now() - disturbed).count();
  if (disturb == Disturb::stop_for_good) peer.kill(SIGKILL);  // a stopped process ends by SIGKILL only
  peer.kill(SIGTERM);
  peer.wait_for(std::chrono::seconds(10));
  r.summary = json::parse(testing::read_file(dir + "/summary.json"), nullptr, false);
  r.plant_csv = testing::read_file(dir + "/plant.csv");
  return r;
}

// A controller stopped for a second (five lockstep timeouts) mid-run is waited for: its status still says
// RUNNING, and when it runs again it answers the state it was sent. The run is the undisturbed run, byte
// for byte (before, the plant stepped on without the command after 0.2 s: a missed period, another run).
TEST(LockstepWait, StoppedControllerIsWaitedForAndTheRunIsTheUndisturbedOne) {
  const PlantRun clean = run_plant("clean", Disturb::none);
  const PlantRun stopped = run_plant("stopped", Disturb::stop_then_continue);
  for (const PlantRun* r : {&clean, &stopped}) {
    ASSERT_TRUE(r->summary.is_object());
    EXPECT_EQ(r->summary["steps"], 6000);
    EXPECT_EQ(r->summary["commands_applied"], 6000);
    EXPECT_EQ(r->summary["missed_periods"], 0);
    EXPECT_EQ(r->summary["lockstep_failure"], "");
  }
  EXPECT_EQ(clean.summary["long_waits"], 0);
  // The one step in flight when the peer stopped waited about the second it was stopped.
  EXPECT_GE(stopped.summary["long_waits"].get<std::uint64_t>(), 1u) << stopped.summary.dump();
  EXPECT_GE(stopped.summary["longest_wait_s"].get<double>(), 0.5) << "the stop did not fall into the run";
  EXPECT_GT(clean.plant_csv.size(), 6000u * 10);
  EXPECT_TRUE(clean.plant_csv == stopped.plant_csv) << "plant.csv differs from the undisturbed run's";
}

// A controller killed mid-run is gone by identity once discovery drops its participant (its lease, Cyclone's
// 10 s): its status loses its writer, and the plant fails the run there, naming it and the step, long
// before the wait limit (60 s here).
TEST(LockstepWait, KilledControllerFailsTheRunByItsLossNamingIt) {
  const PlantRun r = run_plant("killed", Disturb::kill, "30", {"--lockstep-wait-limit", "60"});
  ASSERT_TRUE(r.summary.is_object());
  const std::string failure = r.summary["lockstep_failure"].get<std::string>();
  EXPECT_NE(failure.find("its source 'pd_peer' is gone: its status has no writer any more"),
            std::string::npos)
      << failure;
  const std::uint64_t steps = r.summary["steps"].get<std::uint64_t>();
  EXPECT_GE(steps, kDisturbAt);
  EXPECT_LT(steps, 30000u);
  EXPECT_NE(failure.find("no command for step " + std::to_string(steps)), std::string::npos) << failure;
  EXPECT_EQ(r.summary["missed_periods"], 0);  // it waited, then stopped: no step went on without a command
  EXPECT_LT(r.wall_s, 40.0);                  // the lease (10 s) and discovery's slack, not the 60 s limit
  std::printf("[ lockstep ] killed peer: the run failed %.1f s after the kill: %s\n", r.wall_s,
              failure.c_str());
}

// A controller that is there (announced READY, as the PD peer does) but never answers again fails the run
// after lockstep_wait_limit, naming it and the step.
TEST(LockstepWait, SourceThatNeverAnswersFailsTheRunAfterTheWaitLimit) {
  const PlantRun r = run_plant("limit", Disturb::stop_for_good, "6", {"--lockstep-wait-limit", "1.5"});
  ASSERT_TRUE(r.summary.is_object());
  const std::string failure = r.summary["lockstep_failure"].get<std::string>();
  const std::uint64_t steps = r.summary["steps"].get<std::uint64_t>();
  EXPECT_NE(failure.find("no command for step " + std::to_string(steps) + " after 1.5"), std::string::npos)
      << failure;
  EXPECT_NE(failure.find("(lockstep_wait_limit) although its source 'pd_peer' (ready) lives"),
            std::string::npos)
      << failure;
  EXPECT_GE(steps, kDisturbAt);
  EXPECT_LT(steps, 6000u);
  EXPECT_GE(r.summary["longest_wait_s"].get<double>(), 1.0);
  EXPECT_GE(r.wall_s, 1.5);
  EXPECT_LT(r.wall_s, 10.0);  // well before the 10 s lease: the limit decided, not the loss
}

}  // namespace
}  // namespace ntvarm
