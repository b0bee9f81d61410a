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

// Decompresses to exactly `uncompressed_size` bytes; throws std::runtime_error (naming the algorithm and
// what went wrong) if the input is malformed or does not decompress to exactly that size.
Bytes decompress(Compression c, std::span<const std::uint8_t> input, std::uint64_t uncompressed_size);

}  // namespace ntvarm::mcap
