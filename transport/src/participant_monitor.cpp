#include "ntvarm/transport/participant_monitor.hpp"

#include <dds/dds.h>

#include <cstring>

#include "builtin_topic.hpp"
#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport {

namespace {

// What a participant says it is: its user data when it carries the node prefix, else its entity name. Both
// are whatever the remote process chose to send; they identify, they do not authenticate.
std::string announced_name(const dds_qos_t* qos) {
  if (qos == nullptr) return {};
  void* data = nullptr;
  size_t size = 0;
  std::string name;
  if (dds_qget_userdata(qos, &data, &size) && data != nullptr) {
    const std::string text(static_cast<const char*>(data), size);
    const std::string prefix = kNodeUserDataPrefix;
    if (text.compare(0, prefix.size(), prefix) == 0) name = text.substr(prefix.size());
  }
  dds_free(data);
  if (name.empty()) {
    char* entity_name = nullptr;
    if (dds_qget_entity_name(qos, &entity_name) && entity_name != nullptr) name = entity_name;
    dds_free(entity_name);
  }
  // Printable and bounded: it ends up in logs.
  if (name.size() > 64) name.resize(64);
  for (char& c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  }
  return name;
}

}  // namespace

ParticipantMonitor::ParticipantMonitor(const Participant& participant)
    : reader_(detail::builtin_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, "DCPSParticipant")),
      own_guid_(detail::participant_guid(participant)) {}

std::vector<DiscoveredParticipant> ParticipantMonitor::take() {
  std::vector<DiscoveredParticipant> out;
  detail::take_builtin(reader_, "DCPSParticipant", [&](const void* sample, const dds_sample_info_t& info) {
    DiscoveredParticipant p;
    p.alive = info.instance_state == DDS_IST_ALIVE;
    const auto* s = static_cast<const dds_builtintopic_participant_t*>(sample);
    // The key is set for invalid samples too (a participant that went away).
    std::memcpy(p.guid.data(), s->key.v, p.guid.size());
    if (info.valid_data) p.node_name = announced_name(s->qos);
    p.local = p.guid == own_guid_;
    out.push_back(std::move(p));
  });
  return out;
}

}  // namespace ntvarm::transport
