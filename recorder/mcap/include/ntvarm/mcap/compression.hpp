#pragma once
// Chunk compression: "zstd", "lz4" (LZ4 frame format) or "" (none), the names the MCAP spec defines.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap {

enum class Compression { kNone, kZstd, kLz4 };

std::string_view compression_name(Compression c);
// nullopt for a name this library cannot decompress.
std::optional<Compression> parse_compression(std::string_view name);

Bytes compress(Compression c, std::span<const std::uint8_t> input, int level = 0);

// Compresses one chunk after another with the same algorithm and level, keeping zstd's context (its
// allocation and tables) from one chunk to the next; the output of each is the same as compress()'s.
class Compressor {
 public:
  explicit Compressor(Compression c, int level = 0);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  Bytes compress(std::span<const std::uint8_t> input);

 private:
  Compression compression_;
  int level_;
  void* zstd_ = nullptr;  // ZSTD_CCtx
};

// Decompresses to exactly `uncompressed_size` bytes; throws std::runtime_error (naming the algorithm and
// what went wrong) if the input is malformed or does not decompress to exactly that size.
Bytes decompress(Compression c, std::span<const std::uint8_t> input, std::uint64_t uncompressed_size);

}  // namespace ntvarm::mcap
