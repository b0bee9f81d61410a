// The participants of the endpoints matched with a reader or a writer, by their GUID prefixes: Cyclone's
// dds_get_matched_publications/_subscriptions and their _data getters, for either side.
#pragma once

#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport::detail {

/// `matched` lists the matched endpoints' handles (dds_get_matched_publications or _subscriptions), `data`
/// gets one's description (dds_get_matched_publication_data or _subscription_data); `operation` names the
/// listing in an error ("get_matched_publications on 'TOPIC'", built only on failure).
template <class Matched, class Data>
std::vector<std::array<std::uint8_t, 16>> matched_participants(dds_entity_t entity, Matched matched,
                                                               Data data, const char* operation,
                                                               const std::string& topic_name) {
  // The listing returns the total count, which may exceed the room given: then it is asked again with room
  // for all (more may match in between).
  std::vector<dds_instance_handle_t> handles(64);
  for (;;) {
    const dds_return_t n = matched(entity, handles.data(), handles.size());
    if (n < 0) check_return(n, std::string(operation) + " on '" + topic_name + "'");
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      break;
    }
    handles.resize(static_cast<std::size_t>(n) + 16);
  }
  std::vector<std::array<std::uint8_t, 16>> out;
  for (const dds_instance_handle_t handle : handles) {
    dds_builtintopic_endpoint_t* e = data(entity, handle);
    if (e == nullptr) continue;  // unmatched in between
    std::array<std::uint8_t, 16> guid{};
    std::memcpy(guid.data(), e->participant_key.v, guid.size());
    out.push_back(guid);
    dds_builtintopic_free_endpoint(e);
  }
  return out;
}

}  // namespace ntvarm::transport::detail
