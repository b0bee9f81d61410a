// Realtime: the wall-clock schedule of the plant's states, one slot per period, and how the run kept it: how
// late each state went out after its slot, the deadline misses (a state more than a period behind; the
// schedule then restarts from it) and the windows of the misses and of the missed periods (for a benchmark to
// tell those during a stall of the machine from the node set's own).
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "ntvarm/node/latency_histogram.hpp"
#include "ntvarm/plant/plant_summary.hpp"

namespace ntvarm::plant {

class RealtimeSchedule {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RealtimeSchedule(std::chrono::nanoseconds period) : period_(period) {}

  /// The first state is due (and went out) now.
  void start(Clock::time_point now);
  /// When the current period ends: the next state is due.
  Clock::time_point period_end() const { return slot_ + period_; }
  /// After a pause: the schedule starts again from now; the pause is not a deadline miss.
  void restart(Clock::time_point now) { slot_ = now - period_; }
  /// The state of `step` went out at `now` (`now_wall_ns` on CLOCK_REALTIME): its lateness, and a deadline
  /// miss when it is more than a period behind its slot.
  void state_published(std::uint64_t step, Clock::time_point now, std::int64_t now_wall_ns);
  /// The period of `step` ended without a valid command; the state went out at `state_wall_ns`.
  void missed_period(std::uint64_t step, std::int64_t state_wall_ns, std::int64_t now_wall_ns);

  std::uint64_t deadline_misses() const { return deadline_misses_; }
  const LatencyHistogram& lateness_us() const { return lateness_us_; }
  const std::vector<PlantSummary::MissWindow>& deadline_miss_windows() const {
    return deadline_miss_windows_;
  }
  const std::vector<PlantSummary::MissWindow>& missed_period_windows() const {
    return missed_period_windows_;
  }

 private:
  static void note(std::vector<PlantSummary::MissWindow>& list, std::uint64_t step, std::int64_t from_ns,
                   std::int64_t to_ns);

  std::chrono::nanoseconds period_;
  Clock::time_point slot_{};  // when the current state was due
  std::uint64_t deadline_misses_ = 0;
  LatencyHistogram lateness_us_;  // constant memory, however long the run
  std::vector<PlantSummary::MissWindow> deadline_miss_windows_, missed_period_windows_;
};

}  // namespace ntvarm::plant
