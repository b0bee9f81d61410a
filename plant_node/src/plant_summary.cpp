#include "ntvarm/plant/plant_summary.hpp"

#include <nlohmann/json.hpp>

namespace ntvarm::plant {

namespace {

// nlohmann writes a non-finite number as null, so a diverged run's state stays valid JSON.
nlohmann::ordered_json numbers(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::ordered_json windows(const std::vector<PlantSummary::MissWindow>& list) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const PlantSummary::MissWindow& w : list) a.push_back({w.step, w.from_ns, w.to_ns});
  return a;
}

}  // namespace

std::string PlantSummary::to_json() const {
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["wall_time_s"] = wall_time_s;
  j["commands_applied"] = commands_applied;
  j["rejected"] = {{"bad_size", rejected[1]},
                   {"not_finite", rejected[2]},
                   {"out_of_limits", rejected[3]},
                   {"wrong_source", rejected[4]},
                   {"wrong_step", rejected[5]}};
  j["late_commands"] = late_commands;
  j["missed_periods"] = missed_periods;
  j["deadline_misses"] = deadline_misses;
  j["hold_engagements"] = hold_engagements;
  j["saturated_commands"] = saturated_commands;
  j["failed_writes"] = failed_writes;
  j["latency_p50_us"] = latency_p50_us;
  j["latency_p99_us"] = latency_p99_us;
  j["latency_max_us"] = latency_max_us;
  j["state_lateness_p50_us"] = state_lateness_p50_us;
  j["state_lateness_p99_us"] = state_lateness_p99_us;
  j["state_lateness_max_us"] = state_lateness_max_us;
  j["fifo_priority"] = fifo_priority;
  j["state_write_priority"] = state_write_priority;
  j["receive_thread_commands"] = receive_thread_commands;
  j["answers_after_period_end"] = answers_after_period_end;
  j["memory_locked"] = memory_locked;
  j["cpu"] = cpu;
  j["start_resends"] = start_resends;
  j["sim_requests"] = sim_requests;
  j["repeated_sim_requests"] = repeated_sim_requests;
  j["step_pauses"] = step_pauses;
  j["rejoin_timeouts"] = rejoin_timeouts;
  j["long_waits"] = long_waits;
  j["longest_wait_s"] = longest_wait_s;
  j["lockstep_failure"] = lockstep_failure;
  if (diverged_at_step) {
    j["diverged_at_step"] = *diverged_at_step;
  } else {
    j["diverged_at_step"] = nullptr;
  }
  j["rogue_writers"] = rogue_writers;
  j["rogue_commands"] = rogue_commands;
  j["final_q"] = numbers(final_q);
  j["final_qd"] = numbers(final_qd);
  // Says why final_q/final_qd hold nulls (the arm diverged).
  j["final_state_finite"] = final_q.allFinite() && final_qd.allFinite();
  j["hold_episodes"] = nlohmann::ordered_json::array();
  for (const HoldEpisode& e : hold_episodes) {
    j["hold_episodes"].push_back({{"last_commanded_step", e.last_commanded_step},
                                  {"engaged_step", e.engaged_step},
                                  {"released_step", e.released_step}});
  }
  j["deadline_miss_windows"] = windows(deadline_miss_windows);
  j["missed_period_windows"] = windows(missed_period_windows);
  j["published"] = published.by_topic();
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace ntvarm::plant
