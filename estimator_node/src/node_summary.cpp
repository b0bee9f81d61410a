#include <nlohmann/json.hpp>

#include "ntvarm/estimator/estimator_node.hpp"

namespace ntvarm::estimator {

std::string NodeSummary::to_json() const {
  nlohmann::ordered_json j;
  j["states"] = states;
  j["commands"] = commands;
  j["pairs"] = pairs;
  j["other_source_commands"] = other_source_commands;
  j["duplicates"] = duplicates;
  j["old"] = old;
  j["bad_size"] = bad_size;
  j["not_finite"] = not_finite;
  j["missing"] = missing;
  j["dropped"] = dropped;
  j["estimates"] = estimates;
  j["valid_estimates"] = valid_estimates;
  j["failed_writes"] = failed_writes;
  j["rejected_samples"] = rejected_samples;
  j["first_step"] = first_step;
  j["last_step"] = last_step;
  j["published"] = published.by_topic();
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace ntvarm::estimator
