#include "ntvarm/transport/qos.hpp"

namespace ntvarm::transport {

QosProfile QosProfile::reliable(std::int32_t depth) {
  QosProfile q;
  q.depth = depth;
  return q;
}

QosProfile QosProfile::best_effort(std::int32_t depth) {
  QosProfile q;
  q.reliability = Reliability::best_effort;
  q.depth = depth;
  return q;
}

QosProfile QosProfile::keep_all() {
  QosProfile q;
  q.history = History::keep_all;
  return q;
}

QosProfile QosProfile::never_blocking(std::int32_t depth) { return reliable(depth); }

QosProfile QosProfile::latched(std::int32_t depth) {
  QosProfile q;
  q.durability = Durability::transient_local;
  q.depth = depth;
  return q;
}

QosProfile QosProfile::across_runs() const {
  QosProfile q = *this;
  q.all_runs = true;
  return q;
}

QosProfile QosProfile::in_partitions(std::vector<std::string> names) const {
  QosProfile q = *this;
  q.partitions = std::move(names);
  return q;
}

}  // namespace ntvarm::transport
