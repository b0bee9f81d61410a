#include "ntvarm/transport/publication_monitor.hpp"

#include <dds/dds.h>

#include <cstring>

#include "builtin_topic.hpp"
#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport {

namespace {

QosProfile to_profile(const dds_qos_t* qos) {
  QosProfile p;
  if (qos == nullptr) return p;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t max_blocking = 0;
  if (dds_qget_reliability(qos, &reliability, &max_blocking)) {
    p.reliability =
        reliability == DDS_RELIABILITY_RELIABLE ? Reliability::reliable : Reliability::best_effort;
    if (max_blocking >= 0) p.max_blocking_time = std::chrono::nanoseconds(max_blocking);
  }
  dds_history_kind_t history = DDS_HISTORY_KEEP_LAST;
  std::int32_t depth = 1;
  if (dds_qget_history(qos, &history, &depth)) {
    p.history = history == DDS_HISTORY_KEEP_ALL ? History::keep_all : History::keep_last;
    p.depth = depth >= 1 ? depth : 1;
  }
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  if (dds_qget_durability(qos, &durability)) {
    // Transient and persistent writers also serve late joiners; a transient-local reader matches them.
    p.durability =
        durability == DDS_DURABILITY_VOLATILE ? Durability::volatile_data : Durability::transient_local;
  }
  uint32_t n = 0;
  char** names = nullptr;
  if (dds_qget_partition(qos, &n, &names)) {
    for (uint32_t i = 0; i < n; ++i) {
      // The default partition is the empty name; QosProfile spells it as no partitions.
      if (names[i][0] != '\0') p.partitions.emplace_back(names[i]);
      dds_free(names[i]);
    }
    dds_free(names);
  }
  return p;
}

}  // namespace

PublicationMonitor::PublicationMonitor(const Participant& participant)
    : reader_(detail::builtin_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, "DCPSPublication")),
      own_guid_(detail::participant_guid(participant)) {}

std::vector<DiscoveredPublication> PublicationMonitor::take() {
  std::vector<DiscoveredPublication> out;
  detail::take_builtin(reader_, "DCPSPublication", [&](const void* sample, const dds_sample_info_t& info) {
    DiscoveredPublication p;
    p.publication_handle = info.instance_handle;
    p.alive = info.instance_state == DDS_IST_ALIVE;
    if (info.valid_data) {
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(sample);
      p.topic_name = e->topic_name ? e->topic_name : "";
      p.type_name = e->type_name ? e->type_name : "";
      p.qos = to_profile(e->qos);
      std::memcpy(p.participant_guid.data(), e->participant_key.v, p.participant_guid.size());
      p.local = p.participant_guid == own_guid_;
    }
    out.push_back(std::move(p));
  });
  return out;
}

}  // namespace ntvarm::transport
