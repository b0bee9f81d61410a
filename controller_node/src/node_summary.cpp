#include <nlohmann/json.hpp>

#include "ntvarm/controller/controller_node.hpp"

namespace ntvarm::controller {

// Every counter under its member's name (published is a map of its own).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NodeSummary, states, commands, shadow_commands, failed_writes,
                                   receive_thread_states, bad_states, duplicate_states, other_robot_states,
                                   foreign_states, selects, estimates, estimate_timeouts, slow_estimates,
                                   requests, repeated_requests, timing_dependent, dropped, switch_count,
                                   fallback_active, active, last_event, fifo_priority, cpu, memory_locked)

std::string NodeSummary::to_json() const {
  nlohmann::json j = *this;
  j["published"] = published.by_topic();
  // Names and events may carry what arrived on the wire: a byte that is not UTF-8 is replaced, not refused.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ntvarm::controller
