// Seconds from a command line or a configuration as a steady-clock duration. A value past what int64
// nanoseconds hold (about 292 years: 1e10 s is 1e19 ns) must not wrap around into a negative duration or a
// deadline in the past: it saturates at kLongestWait, so a huge timeout waits and a huge duration runs until
// stopped.
#pragma once

#include <chrono>
#include <cstdint>

namespace ntvarm::node {

/// 100 years: forever for any run, and short enough that a clock's now() plus it, even twice (a wait
/// computed again from what is left of a deadline), stays inside int64 nanoseconds (2^63 ns: 292 years).
inline constexpr std::chrono::nanoseconds kLongestWait = std::chrono::hours(24 * 365 * 100);

/// `seconds` in nanoseconds: NaN and negative count as 0, anything longer than kLongestWait is kLongestWait.
inline std::chrono::nanoseconds seconds_to_ns(double seconds) {
  if (!(seconds > 0.0)) return std::chrono::nanoseconds(0);
  constexpr double kLongest = std::chrono::duration<double>(kLongestWait).count();
  if (!(seconds < kLongest)) return kLongestWait;
  return std::chrono::nanoseconds(static_cast<std::int64_t>(seconds * 1e9));
}

}  // namespace ntvarm::node
