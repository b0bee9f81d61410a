#include "ntvarm/transport/sample.hpp"

#include <cstdint>
#include <cstring>

#include "cdr_stream.hpp"

namespace ntvarm::transport::detail {

namespace {
bool is_fixed_size(const dds_topic_descriptor_t& descriptor) {
  return (descriptor.m_flagset & DDS_TOPIC_FIXED_SIZE) != 0;
}
// Bytes of one element of a sequence of a primitive type; 0 for any other element type.
std::size_t primitive_size(enum dds_stream_typecode t) {
  switch (t) {
    case DDS_OP_VAL_1BY:
    case DDS_OP_VAL_BLN:
      return 1;
    case DDS_OP_VAL_2BY:
      return 2;
    case DDS_OP_VAL_4BY:
      return 4;
    case DDS_OP_VAL_8BY:
      return 8;
    default:
      return 0;
  }
}

// Calls on_sequence(offset, element size) and on_string(offset) for the heap members of a type whose
// members are all primitives, bounded strings (held inline), strings and sequences of primitives, and
// returns true; returns false, having called neither, for any other type (nested structs, unions, arrays,
// optional or external members, ...), whose copy goes through CDR.
template <class OnSequence, class OnString>
bool for_each_heap_member(const dds_topic_descriptor_t& d, OnSequence&& on_sequence, OnString&& on_string,
                          bool check_only) {
  for (const std::uint32_t* op = d.m_ops;;) {
    if (DDS_OP(*op) == DDS_OP_RTS) return true;
    if (DDS_OP(*op) != DDS_OP_ADR || (*op & (DDS_OP_FLAG_EXT | DDS_OP_FLAG_OPT)) != 0u) return false;
    const auto type = DDS_OP_TYPE(*op);
    const std::uint32_t offset = op[1];
    switch (type) {
      case DDS_OP_VAL_1BY:
      case DDS_OP_VAL_2BY:
      case DDS_OP_VAL_4BY:
      case DDS_OP_VAL_8BY:
      case DDS_OP_VAL_BLN:
        op += 2;
        break;
      case DDS_OP_VAL_BST:  // [ADR][offset][bound]
        op += 3;
        break;
      case DDS_OP_VAL_STR:
        if (!check_only) on_string(offset);
        op += 2;
        break;
      case DDS_OP_VAL_SEQ:    // [ADR][offset]
      case DDS_OP_VAL_BSQ: {  // [ADR][offset][bound]
        const std::size_t size = primitive_size(DDS_OP_SUBTYPE(*op));
        if (size == 0) return false;
        if (!check_only) on_sequence(offset, size);
        op += type == DDS_OP_VAL_SEQ ? 2 : 3;
        break;
      }
      default:
        return false;
    }
  }
}

// Frees what a plain type's sequences and strings own (as dds_sample_free does, without interpreting the
// type's ops for every member); false, having freed nothing, for any other type.
bool free_plain(void* sample, const dds_topic_descriptor_t& d) noexcept {
  const auto none = [](auto...) {};
  if (!for_each_heap_member(d, none, none, true)) return false;
  auto* p = static_cast<unsigned char*>(sample);
  for_each_heap_member(
      d,
      [&](std::uint32_t offset, std::size_t) {
        auto* seq = reinterpret_cast<dds_sequence_t*>(p + offset);
        if (seq->_release && seq->_buffer) dds_free(seq->_buffer);
        seq->_buffer = nullptr;
      },
      [&](std::uint32_t offset) {
        char*& str = *reinterpret_cast<char**>(p + offset);
        dds_free(str);
        str = nullptr;
      },
      false);
  return true;
}

// The deep copy of a plain type (see for_each_heap_member): the struct's bytes, then a buffer of its own
// for every sequence and string. Returns false, having changed nothing, for any other type.
bool copy_plain(void* dst, const void* src, const dds_topic_descriptor_t& d) {
  const auto none = [](auto...) {};
  if (!for_each_heap_member(d, none, none, true)) return false;
  free_sample_contents(dst, d);
  std::memcpy(dst, src, d.m_size);
  auto* out = static_cast<unsigned char*>(dst);
  for_each_heap_member(
      d,
      [&](std::uint32_t offset, std::size_t element) {
        auto* seq = reinterpret_cast<dds_sequence_t*>(out + offset);
        const void* from = seq->_buffer;
        const std::size_t bytes = static_cast<std::size_t>(seq->_length) * element;
        *seq = dds_sequence_t{seq->_length, seq->_length, nullptr, false};
        if (bytes == 0) return;
        seq->_buffer = static_cast<std::uint8_t*>(dds_alloc(bytes));
        std::memcpy(seq->_buffer, from, bytes);
        seq->_release = true;
      },
      [&](std::uint32_t offset) {
        char*& str = *reinterpret_cast<char**>(out + offset);
        if (str) str = dds_string_dup(str);
      },
      false);
  return true;
}

}  // namespace

void free_sample_contents(void* sample, const dds_topic_descriptor_t& descriptor) noexcept {
  if (!is_fixed_size(descriptor) && !free_plain(sample, descriptor))
    dds_sample_free(sample, &descriptor, DDS_FREE_CONTENTS);
  std::memset(sample, 0, descriptor.m_size);
}

void copy_sample(void* dst, const void* src, const dds_topic_descriptor_t& descriptor) {
  if (is_fixed_size(descriptor)) {
    std::memcpy(dst, src, descriptor.m_size);
    return;
  }
  if (copy_plain(dst, src, descriptor)) return;
  // Through CDR: the generated descriptor is the only generic description of which members own heap memory.
  const std::vector<unsigned char> payload = write_payload(src, descriptor);
  free_sample_contents(dst, descriptor);
  read_payload(payload, 1, dst, descriptor);
}

}  // namespace ntvarm::transport::detail
