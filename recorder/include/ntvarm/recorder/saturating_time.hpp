// Seconds given on the command line as nanoseconds of log time: a huge value saturates at the largest
// timestamp instead of wrapping around (1e11 s is 1e20 ns, past 2^64), and adding it to a start time does
// too.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace ntvarm::recorder {

/// `seconds` >= 0 (NaN counts as 0) in nanoseconds, at most 2^64 - 1.
inline std::uint64_t seconds_to_ns_saturated(double seconds) {
  if (!(seconds > 0.0)) return 0;
  const double ns = seconds * 1e9;
  // 2^64 as a double: every double below it converts exactly enough, none at or above it may be converted.
  constexpr double kLimit = 18446744073709551616.0;
  if (!(ns < kLimit)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(ns);
}

/// a + b, at most 2^64 - 1.
inline std::uint64_t add_saturated(std::uint64_t a, std::uint64_t b) {
  return b > std::numeric_limits<std::uint64_t>::max() - a ? std::numeric_limits<std::uint64_t>::max()
                                                           : a + b;
}

}  // namespace ntvarm::recorder
