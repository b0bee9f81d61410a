#include "dds_qos.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace ntvarm::transport::detail {

QosPtr endpoint_qos(const QosProfile& profile) {
  if (profile.history == History::keep_last && profile.depth < 1) {
    throw std::invalid_argument("QosProfile: keep_last depth must be >= 1, got " +
                                std::to_string(profile.depth));
  }
  if (profile.max_blocking_time.count() < 0) {
    throw std::invalid_argument("QosProfile: max_blocking_time must not be negative");
  }
  QosPtr q(dds_create_qos());
  dds_qset_reliability(
      q.get(),
      profile.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
      profile.max_blocking_time.count());
  const dds_history_kind_t history =
      profile.history == History::keep_last ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL;
  dds_qset_history(q.get(), history, profile.depth);
  if (profile.durability == Durability::transient_local) {
    dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
    // Cyclone keeps what late joiners get according to the durability-service history.
    dds_qset_durability_service(q.get(), 0, history, profile.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  }
  return q;
}

QosPtr group_qos(const QosProfile& profile) {
  QosPtr q(dds_create_qos());
  if (!profile.partitions.empty()) {
    std::vector<const char*> names;
    names.reserve(profile.partitions.size());
    for (const std::string& p : profile.partitions) names.push_back(p.c_str());
    dds_qset_partition(q.get(), static_cast<uint32_t>(names.size()), names.data());
  }
  return q;
}

}  // namespace ntvarm::transport::detail
