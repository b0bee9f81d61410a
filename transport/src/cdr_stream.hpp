#pragma once

#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ntvarm::transport::detail {

// The payload (no encapsulation header) of a sample in native byte order, XCDR1; throws std::invalid_argument
// naming the type when the sample cannot be serialized (a sequence longer than its bound).
std::vector<unsigned char> write_payload(const void* sample, const dds_topic_descriptor_t& descriptor);

// Reads a native-byte-order payload (already validated/normalized) into a zeroed sample.
void read_payload(std::span<const unsigned char> payload, std::uint32_t xcdr_version, void* sample,
                  const dds_topic_descriptor_t& descriptor);

}  // namespace ntvarm::transport::detail
