#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/qos.hpp"

namespace ntvarm::transport {

// A writer seen through discovery (the DCPSPublication built-in topic).
struct DiscoveredPublication {
  std::string topic_name;
  std::string type_name;
  QosProfile qos;                        // reliability, history/depth, durability, partitions of the writer
  std::uint64_t publication_handle = 0;  // equals SampleInfo::publication_handle of its samples
  std::array<std::uint8_t, 16> participant_guid{};
  bool local = false;  // written by the participant that monitors
  bool alive = true;   // false: the writer went away (disposed / no longer discovered)
};

// Reports the writers of the domain as discovery finds them, including those that existed before.
class PublicationMonitor {
 public:
  explicit PublicationMonitor(const Participant& participant);

  // Every change since the last call (new writers, and writers that went away).
  std::vector<DiscoveredPublication> take();
  // The built-in reader, attachable to a WaitSet through its entity (for the library's own use).
  const detail::HandlePtr& handle() const noexcept { return reader_; }

 private:
  detail::HandlePtr reader_;
  std::array<std::uint8_t, 16> own_guid_{};
};

}  // namespace ntvarm::transport
