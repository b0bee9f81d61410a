#pragma once
// Random-access bytes of an MCAP file (internal): a file read with pread(2), or a buffer in memory.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap::detail {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Reads exactly n bytes at offset; the caller guarantees offset + n <= size().
  virtual void read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const = 0;

  Bytes read(std::uint64_t offset, std::uint64_t n) const;
};

std::unique_ptr<ByteSource> open_file_source(const std::string& path);
std::unique_ptr<ByteSource> make_memory_source(std::span<const std::uint8_t> bytes);

}  // namespace ntvarm::mcap::detail
