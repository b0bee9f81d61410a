#include "ntvarm/transport/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>

#include "cdr_stream.hpp"

namespace ntvarm::transport::detail {

namespace {
// Encapsulation identifiers (first two bytes, big-endian) of the plain CDR encodings a final type can have.
constexpr std::uint16_t kCdrBe = 0x0000;
constexpr std::uint16_t kCdrLe = 0x0001;
constexpr std::uint16_t kCdr2Be = 0x0006;
constexpr std::uint16_t kCdr2Le = 0x0007;
constexpr std::size_t kHeaderSize = 4;
constexpr bool kNativeLittleEndian = std::endian::native == std::endian::little;

std::invalid_argument malformed(const dds_topic_descriptor_t& descriptor, const std::string& why) {
  return std::invalid_argument(std::string("malformed CDR for ") + descriptor.m_typename + ": " + why);
}
}  // namespace

std::vector<std::byte> serialize(const void* sample, const dds_topic_descriptor_t& descriptor) {
  static_assert(kNativeLittleEndian, "serialize() writes native byte order and labels it little-endian");
  const std::vector<unsigned char> payload = write_payload(sample, descriptor);
  std::vector<std::byte> out(kHeaderSize + payload.size());
  out[1] = std::byte{kCdrLe};
  std::memcpy(out.data() + kHeaderSize, payload.data(), payload.size());
  return out;
}

void deserialize(std::span<const std::byte> cdr, void* sample, const dds_topic_descriptor_t& descriptor) {
  if (cdr.size() < kHeaderSize) throw malformed(descriptor, "shorter than the 4-byte encapsulation header");
  const auto id = static_cast<std::uint16_t>((std::to_integer<unsigned>(cdr[0]) << 8) |
                                             std::to_integer<unsigned>(cdr[1]));
  std::uint32_t xcdr_version = 0;
  bool little_endian = false;
  switch (id) {
    case kCdrBe:
      xcdr_version = 1;
      little_endian = false;
      break;
    case kCdrLe:
      xcdr_version = 1;
      little_endian = true;
      break;
    case kCdr2Be:
      xcdr_version = 2;
      little_endian = false;
      break;
    case kCdr2Le:
      xcdr_version = 2;
      little_endian = true;
      break;
    default:
      throw malformed(descriptor, "unsupported encapsulation identifier " + std::to_string(id));
  }
  // Normalization validates lengths and bounds and swaps bytes in place, so work on a copy.
  std::vector<unsigned char> payload(cdr.size() - kHeaderSize);
  std::memcpy(payload.data(), cdr.data() + kHeaderSize, payload.size());
  std::uint32_t offset = 0;
  if (dds_stream_normalize_data(
          reinterpret_cast<char*>(payload.data()), &offset, static_cast<std::uint32_t>(payload.size()),
          little_endian != kNativeLittleEndian, xcdr_version, descriptor.m_ops) == nullptr) {
    throw malformed(descriptor, "truncated, or a length exceeds its bound or the data");
  }
  free_sample_contents(sample, descriptor);
  read_payload(payload, xcdr_version, sample, descriptor);
}

}  // namespace ntvarm::transport::detail
