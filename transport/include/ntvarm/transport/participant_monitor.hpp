#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"

namespace ntvarm::transport {

// A participant seen through discovery (the DCPSParticipant built-in topic).
struct DiscoveredParticipant {
  std::array<std::uint8_t, 16> guid{};  // equals DiscoveredPublication::participant_guid of its writers
  std::string node_name;  // announced in its user data (kNodeUserDataPrefix) or entity name; empty: none
  bool local = false;     // the participant that monitors
  bool alive = true;      // false: it went away
};

// Reports the participants of the domain as discovery finds them, including those that existed before.
class ParticipantMonitor {
 public:
  explicit ParticipantMonitor(const Participant& participant);

  // Every change since the last call.
  std::vector<DiscoveredParticipant> take();

 private:
  detail::HandlePtr reader_;
  std::array<std::uint8_t, 16> own_guid_{};
};

}  // namespace ntvarm::transport
