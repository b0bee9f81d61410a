#pragma once

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ntvarm::transport {

// IDL string<N> fields are char[N + 1] arrays in the generated C types.

// Copies s into dst; throws std::invalid_argument naming `field` when s does not fit (N characters) or holds
// a NUL character.
template <std::size_t Size>
void assign_string(char (&dst)[Size], std::string_view s, std::string_view field) {
  if (s.size() >= Size) {
    throw std::invalid_argument(std::string(field) + ": '" + std::string(s) + "' is " +
                                std::to_string(s.size()) + " characters, more than the bound of " +
                                std::to_string(Size - 1));
  }
  if (s.find('\0') != std::string_view::npos) {
    throw std::invalid_argument(std::string(field) + ": string contains a NUL character");
  }
  std::memcpy(dst, s.data(), s.size());
  std::memset(dst + s.size(), 0, Size - s.size());
}

// The text of a string<N> field (up to its first NUL, never past the array).
template <std::size_t Size>
std::string_view to_string_view(const char (&src)[Size]) noexcept {
  const void* nul = std::memchr(src, '\0', Size);
  return {src, nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - src) : Size};
}

}  // namespace ntvarm::transport
