#include "ntvarm/wire/rate_limit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ntvarm::wire {

void validate(const RateLimitParams& p) {
  if (!std::isfinite(p.rate) || p.rate < 0.0) throw std::invalid_argument("rate must be finite and >= 0");
  if (!std::isfinite(p.burst) || p.burst < 1.0)
    throw std::invalid_argument("rate_burst must be finite and >= 1");
}

bool TokenBucket::admit(const RateLimitParams& p, double t) {
  if (!p.enabled()) {
    last_time_.reset();
    return true;
  }
  tokens_ = last_time_ ? std::min(p.burst, tokens_ + std::max(0.0, t - *last_time_) * p.rate) : p.burst;
  last_time_ = t;
  // A small allowance so that tokens accumulated in exact steps of 1/rate are not lost to rounding.
  if (tokens_ >= 1.0 - 1e-9) {
    tokens_ = std::max(0.0, tokens_ - 1.0);
    return true;
  }
  return false;
}

}  // namespace ntvarm::wire
