// A rate limit as a token bucket: `rate` tokens per second accumulate up to `burst`; a sample takes one token
// or, when there is none, is refused (counted rate-limited; in lockstep it is then treated as lost). The
// bucket starts full. Over any window of length T at most burst + rate * T samples pass. Time is whatever
// clock the caller uses (wall seconds in realtime, simulated seconds in lockstep).
#pragma once

#include <optional>

namespace ntvarm::wire {

struct RateLimitParams {
  double rate = 0.0;   // samples per second; 0 = unlimited
  double burst = 1.0;  // bucket depth in samples, >= 1

  bool enabled() const { return rate > 0.0; }

  bool operator==(const RateLimitParams&) const = default;
};

/// Throws std::invalid_argument for a negative or non-finite rate, or a burst below 1.
void validate(const RateLimitParams& params);

class TokenBucket {
 public:
  /// Whether a sample at time t (non-decreasing between calls) may pass; always true when disabled.
  bool admit(const RateLimitParams& params, double t);

 private:
  double tokens_ = 0.0;
  std::optional<double> last_time_;
};

}  // namespace ntvarm::wire
