#pragma once

// What ParticipantMonitor and PublicationMonitor share: a reader of one of DDS's built-in discovery topics,
// the GUID of the participant that owns it (to tell its own entities apart), and taking every waiting sample.

#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <string>

#include "ntvarm/transport/error.hpp"
#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"

namespace ntvarm::transport::detail {

inline HandlePtr builtin_reader(const Participant& participant, dds_entity_t builtin_topic,
                                const std::string& topic_name) {
  return adopt(dds_create_reader(participant.handle()->entity(), builtin_topic, nullptr, nullptr),
               "create_reader for " + topic_name, {participant.handle()});
}

inline std::array<std::uint8_t, 16> participant_guid(const Participant& participant) {
  dds_guid_t guid;
  check_return(dds_get_guid(participant.handle()->entity(), &guid), "get_guid of the participant");
  std::array<std::uint8_t, 16> out{};
  std::memcpy(out.data(), guid.v, out.size());
  return out;
}

// Takes every waiting sample in batches, calling on_sample(const void* sample, const dds_sample_info_t&) for
// each, invalid ones (an entity that went away: only the key is set) included; the loan of a batch is
// returned after its samples were handled.
template <class OnSample>
void take_builtin(const HandlePtr& reader, const char* topic_name, OnSample&& on_sample) {
  constexpr std::size_t kBatch = 64;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader->entity(), samples, infos, kBatch, kBatch);
    check_return(n, std::string("take on ") + topic_name);
    for (dds_return_t i = 0; i < n; ++i) on_sample(static_cast<const void*>(samples[i]), infos[i]);
    if (n > 0) dds_return_loan(reader->entity(), samples, n);
    if (n < static_cast<dds_return_t>(kBatch)) break;
  }
}

}  // namespace ntvarm::transport::detail
