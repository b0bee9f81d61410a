// The plant's pure bookkeeping: the run summary's JSON, the safe hold's engage/release rule and the realtime
// schedule's deadline misses.
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <nlohmann/json.hpp>

#include "ntvarm/plant/hold_supervisor.hpp"
#include "ntvarm/plant/plant_summary.hpp"
#include "ntvarm/plant/realtime_schedule.hpp"

namespace ntvarm::plant {
namespace {

TEST(PlantSummary, JsonKeepsItsKeysAndWritesNullForNonFiniteNumbers) {
  PlantSummary s;
  s.steps = 7;
  s.rejected[2] = 3;
  s.latency_max_us = std::numeric_limits<double>::infinity();
  s.final_q = Eigen::Vector2d(std::nan(""), 0.5);
  s.final_qd = Eigen::Vector2d(1.0, -2.0);
  s.hold_episodes.push_back({4, 5, 6});
  s.deadline_miss_windows.push_back({1, -2, 3});
  // nlohmann's parser is strict (no NaN, no Infinity): it throws on what is not JSON.
  const nlohmann::json j = nlohmann::json::parse(s.to_json());
  for (const char* key : {"steps",
                          "wall_time_s",
                          "commands_applied",
                          "rejected",
                          "late_commands",
                          "missed_periods",
                          "deadline_misses",
                          "hold_engagements",
                          "saturated_commands",
                          "failed_writes",
                          "latency_p50_us",
                          "latency_p99_us",
                          "latency_max_us",
                          "state_lateness_p50_us",
                          "state_lateness_p99_us",
                          "state_lateness_max_us",
                          "fifo_priority",
                          "state_write_priority",
                          "receive_thread_commands",
                          "answers_after_period_end",
                          "memory_locked",
                          "cpu",
                          "start_resends",
                          "sim_requests",
                          "repeated_sim_requests",
                          "rogue_writers",
                          "rogue_commands",
                          "final_q",
                          "final_qd",
                          "hold_episodes",
                          "deadline_miss_windows",
                          "missed_period_windows",
                          "published"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["steps"], 7);
  EXPECT_EQ(j["rejected"]["not_finite"], 3);
  EXPECT_TRUE(j["latency_max_us"].is_null());
  EXPECT_TRUE(j["final_q"][0].is_null());
  EXPECT_EQ(j["final_q"][1], 0.5);
  EXPECT_EQ(j["final_qd"][1], -2.0);
  EXPECT_FALSE(j["final_state_finite"].get<bool>());
  EXPECT_EQ(j["hold_episodes"][0]["engaged_step"], 5);
  EXPECT_EQ(j["deadline_miss_windows"][0], nlohmann::json({1, -2, 3}));
  EXPECT_TRUE(j["published"].is_object());
}

TEST(HoldSupervisor, EngagesAfterTheLimitAndReleasesOnTheNextCommand) {
  HoldSupervisor hold(3, "plant");
  EXPECT_EQ(hold.command_arrived(10), HoldSupervisor::Change::none);
  EXPECT_EQ(hold.period_missed(11), HoldSupervisor::Change::none);
  EXPECT_EQ(hold.period_missed(12), HoldSupervisor::Change::none);
  EXPECT_EQ(hold.period_missed(13), HoldSupervisor::Change::engaged);
  EXPECT_TRUE(hold.active());
  EXPECT_EQ(hold.period_missed(14), HoldSupervisor::Change::none);  // engaged once per episode
  EXPECT_EQ(hold.command_arrived(15), HoldSupervisor::Change::released);
  EXPECT_FALSE(hold.active());
  EXPECT_EQ(hold.missed_periods(), 4u);
  ASSERT_EQ(hold.episodes().size(), 1u);
  EXPECT_EQ(hold.episodes()[0].last_commanded_step, 10u);
  EXPECT_EQ(hold.episodes()[0].engaged_step, 13u);
  EXPECT_EQ(hold.episodes()[0].released_step, 15u);
}

TEST(RealtimeSchedule, AStateMoreThanAPeriodBehindIsADeadlineMissAndRestartsTheSchedule) {
  using namespace std::chrono_literals;
  RealtimeSchedule schedule(1ms);
  const RealtimeSchedule::Clock::time_point t0{};
  schedule.start(t0);
  EXPECT_EQ(schedule.period_end(), t0 + 1ms);
  schedule.state_published(1, t0 + 1ms + 500us, 0);  // half a period late: no miss
  EXPECT_EQ(schedule.deadline_misses(), 0u);
  schedule.state_published(2, t0 + 3ms + 100us, 1'000'000);  // 1.1 periods late
  EXPECT_EQ(schedule.deadline_misses(), 1u);
  ASSERT_EQ(schedule.deadline_miss_windows().size(), 1u);
  EXPECT_EQ(schedule.deadline_miss_windows()[0].step, 2u);
  EXPECT_EQ(schedule.deadline_miss_windows()[0].to_ns - schedule.deadline_miss_windows()[0].from_ns,
            1'100'000);
  EXPECT_EQ(schedule.period_end(), t0 + 4ms + 100us);  // the schedule starts again from the late state
  EXPECT_EQ(schedule.lateness_us().count(), 3u);
}

}  // namespace
}  // namespace ntvarm::plant
