#include <dds/dds.h>

#include <cstring>

#include "ntvarm/transport/cdr.hpp"
#include "ntvarm/transport/sample.hpp"
#include "ntvarm/transport/serialized_reader.hpp"
#include "ntvarm/transport/serialized_writer.hpp"
#include "ntvarm/transport/topic.hpp"

namespace ntvarm::transport {

UntypedTopic::UntypedTopic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
                           std::string name)
    : name_(participant.topic_remap().resolve(name)),
      descriptor_(&descriptor),
      handle_(detail::create_topic(participant, descriptor, name_)) {}

SerializedWriter::SerializedWriter(const Participant& participant, const UntypedTopic& topic,
                                   const QosProfile& qos)
    : WriterBase(participant, topic.handle(), topic.name(), qos),
      descriptor_(&topic.descriptor()),
      buffer_((descriptor_->m_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t) + 1) {}

SerializedWriter::~SerializedWriter() {
  if (!buffer_.empty()) detail::free_sample_contents(buffer_.data(), *descriptor_);
}

void SerializedWriter::write_cdr(std::span<const std::byte> cdr) {
  // deserialize() frees what the previous sample left in the buffer before decoding into it.
  detail::deserialize(cdr, buffer_.data(), *descriptor_);
  write_untyped(buffer_.data());
}

}  // namespace ntvarm::transport
