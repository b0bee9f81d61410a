#include <nlohmann/json.hpp>

#include "ntvarm/estimator/estimator_node.hpp"

namespace ntvarm::estimator {

// Every counter under its member's name (published is a map of its own).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NodeSummary, states, commands, pairs, other_source_commands, duplicates,
                                   old, bad_size, not_finite, missing, dropped, estimates, valid_estimates,
                                   failed_writes, rejected_samples, first_step, last_step)

std::string NodeSummary::to_json() const {
  nlohmann::json j = *this;
  j["published"] = published.by_topic();
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ntvarm::estimator
