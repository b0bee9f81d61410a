#include "ntvarm/transport/participant_monitor.hpp"

#include <dds/dds.h>

#include <cstring>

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
    : reader_(detail::adopt(dds_create_reader(participant.handle()->entity(),
                                              DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                            "create_reader for DCPSParticipant", {participant.handle()})) {
  dds_guid_t guid;
  check_return(dds_get_guid(participant.handle()->entity(), &guid), "get_guid of the participant");
  std::memcpy(own_guid_.data(), guid.v, own_guid_.size());
}

std::vector<DiscoveredParticipant> ParticipantMonitor::take() {
  std::vector<DiscoveredParticipant> out;
  constexpr std::size_t kBatch = 32;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader_->entity(), samples, infos, kBatch, kBatch);
    check_return(n, "take on DCPSParticipant");
    for (dds_return_t i = 0; i < n; ++i) {
      DiscoveredParticipant p;
      p.alive = infos[i].instance_state == DDS_IST_ALIVE;
      const auto* s = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      // The key is set for invalid samples too (a participant that went away).
      std::memcpy(p.guid.data(), s->key.v, p.guid.size());
      if (infos[i].valid_data) p.node_name = announced_name(s->qos);
      p.local = p.guid == own_guid_;
      out.push_back(std::move(p));
    }
    if (n > 0) dds_return_loan(reader_->entity(), samples, n);
    if (n < static_cast<dds_return_t>(kBatch)) break;
  }
  return out;
}

}  // namespace ntvarm::transport
