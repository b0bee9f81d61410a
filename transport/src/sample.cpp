#include "ntvarm/transport/sample.hpp"

#include <cstring>

#include "cdr_stream.hpp"

namespace ntvarm::transport::detail {

namespace {
bool is_fixed_size(const dds_topic_descriptor_t& descriptor) {
  return (descriptor.m_flagset & DDS_TOPIC_FIXED_SIZE) != 0;
}
}  // namespace

void free_sample_contents(void* sample, const dds_topic_descriptor_t& descriptor) noexcept {
  if (!is_fixed_size(descriptor)) dds_sample_free(sample, &descriptor, DDS_FREE_CONTENTS);
  std::memset(sample, 0, descriptor.m_size);
}

void copy_sample(void* dst, const void* src, const dds_topic_descriptor_t& descriptor) {
  if (is_fixed_size(descriptor)) {
    std::memcpy(dst, src, descriptor.m_size);
    return;
  }
  // Through CDR: the generated descriptor is the only generic description of which members own heap memory.
  const std::vector<unsigned char> payload = write_payload(src, descriptor);
  free_sample_contents(dst, descriptor);
  read_payload(payload, 1, dst, descriptor);
}

}  // namespace ntvarm::transport::detail
