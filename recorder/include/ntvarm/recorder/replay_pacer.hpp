#pragma once
// The wall-clock schedule of `recorder play`: the first message of a pass is published at once, every later
// one (log_time - first_log_time) / rate after it; rate 0 publishes as fast as possible. While the run is
// paused the pacer holds, a step request releases one message at once. When a message was held by a pause
// (stepped, or resumed after its time), the schedule restarts from it, so the recorded gaps are kept from
// there on. A message late for any other reason (the player was not scheduled in time) is published at
// once and the schedule kept, so the recorded timeline is kept too.
//
// Waiting sleeps on an absolute deadline of the given clock (CLOCK_MONOTONIC unless a test gives another);
// with `spin` > 0 the last `spin` before a deadline is a busy wait, which avoids the timer wake-up latency
// (tens of µs idle, up to milliseconds on a loaded machine) at the cost of that much CPU per message.
#include <chrono>
#include <cstdint>
#include <optional>

#include "ntvarm/recorder/pacer_clock.hpp"
#include "ntvarm/recorder/run_control.hpp"

namespace ntvarm::recorder {

class ReplayPacer {
 public:
  using time_point = PacerClock::time_point;

  enum class Outcome {
    kDue,      // publish now (on schedule, or late)
    kStepped,  // publish now: a step released it while paused
    kStopped,  // stop requested: do not publish
  };

  // Throws std::invalid_argument for a negative or NaN rate or a negative spin.
  explicit ReplayPacer(double rate, std::chrono::nanoseconds spin = std::chrono::nanoseconds::zero(),
                       const PacerClock& clock = monotonic_clock());

  // Blocks until the message logged at `log_time_ns` is due (see above).
  Outcome wait(std::uint64_t log_time_ns, RunControl& control);
  // The next message starts a new schedule (a new pass over the file).
  void restart() { first_log_.reset(); }

 private:
  time_point due(std::uint64_t log_time_ns) const;

  double rate_;
  std::chrono::nanoseconds spin_;
  const PacerClock* clock_;  // not owned; outlives the pacer
  std::optional<std::uint64_t> first_log_;
  time_point base_;
};

}  // namespace ntvarm::recorder
