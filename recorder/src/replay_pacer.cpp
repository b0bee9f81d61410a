#include "ntvarm/recorder/replay_pacer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ntvarm::recorder {

namespace {
// Longest single sleep, so a pause, step or stop request is seen soon even before a far deadline.
constexpr std::chrono::milliseconds kMaxSleep{20};
constexpr std::chrono::milliseconds kPausedPoll{2};
}  // namespace

ReplayPacer::ReplayPacer(double rate, std::chrono::nanoseconds spin, const PacerClock& clock)
    : rate_(rate), spin_(spin), clock_(&clock) {
  if (!(rate >= 0.0) || !std::isfinite(rate)) throw std::invalid_argument("play: --rate must be >= 0");
  // A rate above 0 but below 1e-6 stretches a second of log time past 11 days, and 2^64 ns of log time past
  // what a steady_clock time point holds: refused rather than overflowed.
  if (rate > 0.0 && rate < 1e-6) throw std::invalid_argument("play: --rate must be 0 or at least 1e-6");
  if (spin < std::chrono::nanoseconds::zero()) throw std::invalid_argument("play: --spin-us must be >= 0");
}

ReplayPacer::time_point ReplayPacer::due(std::uint64_t log_time_ns) const {
  if (rate_ == 0.0) return base_;
  const std::uint64_t since_first = log_time_ns - std::min(log_time_ns, *first_log_);
  return base_ + std::chrono::duration_cast<time_point::duration>(
                     std::chrono::duration<double, std::nano>(static_cast<double>(since_first) / rate_));
}

ReplayPacer::Outcome ReplayPacer::wait(std::uint64_t log_time_ns, RunControl& control) {
  if (!first_log_) {
    first_log_ = log_time_ns;
    base_ = clock_->now();
  }
  bool stepped = false, held = false;
  while (!control.stop_requested()) {
    if (control.paused()) {
      held = true;
      if (control.take_step()) {
        stepped = true;
        break;
      }
      clock_->sleep_until(clock_->now() + kPausedPoll);
      continue;
    }
    if (rate_ == 0.0) break;
    const auto when = due(log_time_ns);
    const auto now = clock_->now();
    if (now >= when) break;
    if (when - now > spin_) {
      clock_->sleep_until(std::min(when - spin_, now + kMaxSleep));
    }
    // else: busy-wait the last `spin_` (the loop re-reads the clock).
  }
  if (control.stop_requested()) return Outcome::kStopped;
  const auto now = clock_->now();
  if (rate_ > 0.0 && held && now > due(log_time_ns)) {
    // Keep the recorded gaps from this message on rather than catch up.
    base_ = now - (due(log_time_ns) - base_);
  }
  return stepped ? Outcome::kStepped : Outcome::kDue;
}

}  // namespace ntvarm::recorder
