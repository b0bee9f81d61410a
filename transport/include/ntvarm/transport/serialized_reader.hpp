#pragma once

#include <string>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/qos.hpp"
#include "ntvarm/transport/reader.hpp"

namespace ntvarm::transport {

// A topic whose type is chosen at run time by its descriptor (a recorder or player handles every type alike).
// Move-only.
class UntypedTopic {
 public:
  UntypedTopic(const Participant& participant, const dds_topic_descriptor_t& descriptor, std::string name);

  const std::string& name() const noexcept { return name_; }
  const dds_topic_descriptor_t& descriptor() const noexcept { return *descriptor_; }
  const detail::HandlePtr& handle() const noexcept { return handle_; }

 private:
  std::string name_;
  const dds_topic_descriptor_t* descriptor_;
  detail::HandlePtr handle_;
};

// A reader that only hands out samples as CDR bytes (take_serialized), for any type. Attachable to a WaitSet.
class SerializedReader : public ReaderBase {
 public:
  SerializedReader(const Participant& participant, const UntypedTopic& topic, const QosProfile& qos)
      : ReaderBase(participant, topic.handle(), topic.name(), qos) {}
};

}  // namespace ntvarm::transport
