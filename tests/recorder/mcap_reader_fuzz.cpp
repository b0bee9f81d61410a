// libFuzzer target over the MCAP reader (indexed and scanning paths).
#include <cstddef>
#include <cstdint>

#include "mcap_exercise.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  ntvarm::mcap::testing::exercise_reader(bytes, false);
  ntvarm::mcap::testing::exercise_reader(bytes, true);
  return 0;
}
