#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/sample.hpp"

namespace ntvarm::transport {

namespace detail {
std::vector<std::byte> serialize(const void* sample, const dds_topic_descriptor_t& descriptor);
void deserialize(std::span<const std::byte> cdr, void* sample, const dds_topic_descriptor_t& descriptor);
}  // namespace detail

// Little-endian XCDR1 with its encapsulation header, as DDS puts the (final) ntvarm types on the wire. Throws
// std::invalid_argument when a sequence exceeds its bound.
template <msg::Message T>
std::vector<std::byte> serialize(const T& sample) {
  return detail::serialize(&sample, msg::MessageTraits<T>::descriptor());
}

// Decodes CDR of either byte order with its encapsulation header (from take_serialized or a recording);
// throws std::invalid_argument when the bytes are not a valid T (truncated, bad header, bounds exceeded).
template <msg::Message T>
Sample<T> deserialize(std::span<const std::byte> cdr) {
  Sample<T> out;
  detail::deserialize(cdr, &out.get(), msg::MessageTraits<T>::descriptor());
  return out;
}

}  // namespace ntvarm::transport
