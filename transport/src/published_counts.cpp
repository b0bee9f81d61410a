#include "ntvarm/transport/published_counts.hpp"

#include <nlohmann/json.hpp>

namespace ntvarm::transport {

PublishedCounts& PublishedCounts::add(const WriterBase& writer) {
  by_topic_[writer.topic_name()] += writer.written();
  return *this;
}

std::string PublishedCounts::to_json() const {
  // A topic name is not checked for UTF-8: an invalid byte is replaced rather than refused.
  return nlohmann::json(by_topic_).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ntvarm::transport
