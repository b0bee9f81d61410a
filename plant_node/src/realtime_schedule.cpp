#include "ntvarm/plant/realtime_schedule.hpp"

namespace ntvarm::plant {

void RealtimeSchedule::start(Clock::time_point now) {
  slot_ = now;
  lateness_us_.add(0.0);
}

void RealtimeSchedule::state_published(std::uint64_t step, Clock::time_point now, std::int64_t now_wall_ns) {
  slot_ = slot_ + period_;
  lateness_us_.add(std::chrono::duration<double, std::micro>(now - slot_).count());
  if (now > slot_ + period_) {  // the loop fell more than a period behind the wall clock
    ++deadline_misses_;
    note(deadline_miss_windows_, step, now_wall_ns - std::chrono::nanoseconds(now - slot_).count(),
         now_wall_ns);
    slot_ = now;
  }
}

void RealtimeSchedule::missed_period(std::uint64_t step, std::int64_t state_wall_ns,
                                     std::int64_t now_wall_ns) {
  note(missed_period_windows_, step, state_wall_ns, now_wall_ns);
}

void RealtimeSchedule::note(std::vector<PlantSummary::MissWindow>& list, std::uint64_t step,
                            std::int64_t from_ns, std::int64_t to_ns) {
  if (list.size() < PlantSummary::kMaxListedMisses) list.push_back({step, from_ns, to_ns});
}

}  // namespace ntvarm::plant
