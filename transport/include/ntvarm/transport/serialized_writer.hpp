#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ntvarm/transport/qos.hpp"
#include "ntvarm/transport/serialized_reader.hpp"
#include "ntvarm/transport/writer.hpp"

namespace ntvarm::transport {

// Publishes samples given as CDR bytes (with the 4-byte encapsulation header, as take_serialized returns them
// and MCAP "cdr" stores them) on a topic of any type. The bytes are decoded through the topic's descriptor
// into a sample buffer and written, so DDS validates them like any other sample; for the final ntvarm types
// the bytes on the wire equal the input (XCDR1 little-endian, zero padding). Not thread-safe (one buffer).
class SerializedWriter : public WriterBase {
 public:
  SerializedWriter(const Participant& participant, const UntypedTopic& topic, const QosProfile& qos);
  ~SerializedWriter();
  SerializedWriter(SerializedWriter&&) noexcept = default;
  SerializedWriter& operator=(SerializedWriter&&) noexcept = default;

  // Throws std::invalid_argument when the bytes are not a valid sample of the type, DdsError when DDS refuses
  // the write.
  void write_cdr(std::span<const std::byte> cdr);

 private:
  const dds_topic_descriptor_t* descriptor_;
  std::vector<std::max_align_t> buffer_;  // one zeroed sample of descriptor_->m_size bytes, suitably aligned
};

}  // namespace ntvarm::transport
