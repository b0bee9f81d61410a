#pragma once
// The clock `recorder play` reads and sleeps on. The real one is CLOCK_MONOTONIC with absolute-deadline
// sleeps (no drift with wake-up delays); tests give the pacer a simulated clock, so its schedule is checked
// exactly and without the wall clock of a loaded machine.
#include <chrono>

namespace ntvarm::recorder {

class PacerClock {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  virtual ~PacerClock() = default;
  virtual time_point now() const = 0;
  // Returns at `t` or later; a `t` in the past returns at once.
  virtual void sleep_until(time_point t) const = 0;
};

// steady_clock is CLOCK_MONOTONIC (libstdc++); sleeps are clock_nanosleep on an absolute deadline.
class MonotonicClock final : public PacerClock {
 public:
  time_point now() const override;
  void sleep_until(time_point t) const override;
};

// The process's monotonic clock (stateless: one instance serves every pacer).
const PacerClock& monotonic_clock();

}  // namespace ntvarm::recorder
