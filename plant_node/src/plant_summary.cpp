#include "ntvarm/plant/plant_summary.hpp"

#include <sstream>

namespace ntvarm::plant {

namespace {

std::string json_vector(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v(i);
  os << "]";
  return os.str();
}

}  // namespace

std::string PlantSummary::to_json() const {
  std::ostringstream os;
  os.precision(10);
  os << "{\"steps\": " << steps << ", \"wall_time_s\": " << wall_time_s
     << ", \"commands_applied\": " << commands_applied << ", \"rejected\": {\"bad_size\": " << rejected[1]
     << ", \"not_finite\": " << rejected[2] << ", \"out_of_limits\": " << rejected[3]
     << ", \"wrong_source\": " << rejected[4] << ", \"wrong_step\": " << rejected[5]
     << "}, \"late_commands\": " << late_commands << ", \"missed_periods\": " << missed_periods
     << ", \"deadline_misses\": " << deadline_misses << ", \"hold_engagements\": " << hold_engagements
     << ", \"saturated_commands\": " << saturated_commands << ", \"failed_writes\": " << failed_writes
     << ", \"latency_p50_us\": " << latency_p50_us << ", \"latency_p99_us\": " << latency_p99_us
     << ", \"latency_max_us\": " << latency_max_us << ", \"state_lateness_p50_us\": " << state_lateness_p50_us
     << ", \"state_lateness_p99_us\": " << state_lateness_p99_us
     << ", \"state_lateness_max_us\": " << state_lateness_max_us << ", \"fifo_priority\": " << fifo_priority
     << ", \"state_write_priority\": " << state_write_priority
     << ", \"receive_thread_commands\": " << receive_thread_commands
     << ", \"memory_locked\": " << (memory_locked ? "true" : "false") << ", \"cpu\": " << cpu
     << ", \"start_resends\": " << start_resends << ", \"rogue_writers\": " << rogue_writers
     << ", \"rogue_commands\": " << rogue_commands << ", \"final_q\": " << json_vector(final_q)
     << ", \"final_qd\": " << json_vector(final_qd) << ", \"hold_episodes\": [";
  for (std::size_t i = 0; i < hold_episodes.size(); ++i) {
    os << (i ? ", " : "") << "{\"last_commanded_step\": " << hold_episodes[i].last_commanded_step
       << ", \"engaged_step\": " << hold_episodes[i].engaged_step
       << ", \"released_step\": " << hold_episodes[i].released_step << "}";
  }
  os << "]";
  for (const auto& [name, list] : {std::pair{"deadline_miss_windows", &deadline_miss_windows},
                                   std::pair{"missed_period_windows", &missed_period_windows}}) {
    os << ", \"" << name << "\": [";
    for (std::size_t i = 0; i < list->size(); ++i) {
      const MissWindow& w = (*list)[i];
      os << (i ? ", " : "") << "[" << w.step << ", " << w.from_ns << ", " << w.to_ns << "]";
    }
    os << "]";
  }
  os << ", \"published\": " << published.to_json() << "}";
  return os.str();
}

}  // namespace ntvarm::plant
