#include "ntvarm/recorder/pacer_clock.hpp"

#include <time.h>

#include <cerrno>

namespace ntvarm::recorder {

PacerClock::time_point MonotonicClock::now() const { return std::chrono::steady_clock::now(); }

void MonotonicClock::sleep_until(time_point t) const {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  if (ns <= 0) return;
  const timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

const PacerClock& monotonic_clock() {
  static const MonotonicClock clock;
  return clock;
}

}  // namespace ntvarm::recorder
