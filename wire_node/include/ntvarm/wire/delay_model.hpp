// Added delay with jitter: each sample is delayed by max(0, delay + jitter draw), the draw uniform on
// [-jitter, jitter] or normal with standard deviation jitter (tc netem's "delay D J distribution").
// A negative draw is clipped to zero (a link cannot deliver before it was sent), which shifts the mean
// when jitter reaches past the delay: clipped_mean()/clipped_stddev() give the moments of what draw()
// actually returns.
#pragma once

#include "ntvarm/wire/distribution.hpp"
#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

struct DelayParams {
  double delay = 0.0;   // s, >= 0
  double jitter = 0.0;  // s, >= 0
  Distribution distribution = Distribution::uniform;

  bool operator==(const DelayParams&) const = default;
};

/// Throws std::invalid_argument when delay or jitter is negative or not finite.
void validate(const DelayParams& params);

/// One delay draw [s], >= 0 (one centered draw per call, also when jitter is 0).
double draw_delay(const DelayParams& params, RandomStream& random);

/// Mean and standard deviation of draw_delay's distribution (with the clipping at zero).
double clipped_mean(const DelayParams& params);
double clipped_stddev(const DelayParams& params);

}  // namespace ntvarm::wire
