#pragma once
// CRC-32 as used by MCAP (the IEEE 802.3 / zlib polynomial, reflected 0xEDB88320, init and xorout
// 0xFFFFFFFF).
#include <cstddef>
#include <cstdint>
#include <span>

namespace ntvarm::mcap {

// Incremental form: start from crc32_init(), feed crc32_update(), finish with crc32_final().
inline constexpr std::uint32_t crc32_init() { return 0xFFFFFFFFu; }
std::uint32_t crc32_update(std::uint32_t state, std::span<const std::uint8_t> bytes);
inline constexpr std::uint32_t crc32_final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }

inline std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  return crc32_final(crc32_update(crc32_init(), bytes));
}

}  // namespace ntvarm::mcap
