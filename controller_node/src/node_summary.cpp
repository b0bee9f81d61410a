#include <nlohmann/json.hpp>

#include "ntvarm/controller/controller_node.hpp"

namespace ntvarm::controller {

std::string NodeSummary::to_json() const {
  nlohmann::ordered_json j;
  j["states"] = states;
  j["commands"] = commands;
  j["shadow_commands"] = shadow_commands;
  j["failed_writes"] = failed_writes;
  j["receive_thread_states"] = receive_thread_states;
  j["bad_states"] = bad_states;
  j["duplicate_states"] = duplicate_states;
  j["other_robot_states"] = other_robot_states;
  j["foreign_states"] = foreign_states;
  j["selects"] = selects;
  j["estimates"] = estimates;
  j["estimate_timeouts"] = estimate_timeouts;
  j["slow_estimates"] = slow_estimates;
  j["requests"] = requests;
  j["repeated_requests"] = repeated_requests;
  j["timing_dependent"] = timing_dependent;
  j["dropped"] = dropped;
  j["switch_count"] = switch_count;
  j["fallback_active"] = fallback_active;
  j["active"] = active;
  j["last_event"] = last_event;
  j["fifo_priority"] = fifo_priority;
  j["cpu"] = cpu;
  j["memory_locked"] = memory_locked;
  j["published"] = published.by_topic();
  // Names and events may carry what arrived on the wire: a byte that is not UTF-8 is replaced, not refused.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace ntvarm::controller
