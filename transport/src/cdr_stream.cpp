#include "cdr_stream.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <stdexcept>
#include <string>

namespace ntvarm::transport::detail {

namespace {
constexpr std::uint32_t kXcdr1 = 1;
}

std::vector<unsigned char> write_payload(const void* sample, const dds_topic_descriptor_t& descriptor) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, kXcdr1);
  const bool ok = dds_stream_write(&os, static_cast<const char*>(sample), descriptor.m_ops) != nullptr;
  std::vector<unsigned char> out;
  if (ok) {
    out.assign(os.m_buffer, os.m_buffer + os.m_index);
    dds_ostream_fini(&os);
  } else {
    // A failed dds_stream_write has already released the stream's buffer (0.10.2; fini would free it twice).
    throw std::invalid_argument(std::string("cannot serialize a ") + descriptor.m_typename +
                                ": a sequence or string exceeds its bound");
  }
  return out;
}

void read_payload(std::span<const unsigned char> payload, std::uint32_t xcdr_version, void* sample,
                  const dds_topic_descriptor_t& descriptor) {
  dds_istream_t is;
  dds_istream_init(&is, static_cast<std::uint32_t>(payload.size()), payload.data(), xcdr_version);
  dds_stream_read(&is, static_cast<char*>(sample), descriptor.m_ops);
  dds_istream_fini(&is);
}

}  // namespace ntvarm::transport::detail
