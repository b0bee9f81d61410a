// Independent (Bernoulli) loss: every sample is lost with the same probability, whatever happened before
// (tc netem's "loss random P").
#pragma once

#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

/// Throws std::invalid_argument naming `key` unless 0 <= p <= 1.
void validate_probability(double p, const char* key);

/// One draw: true when the sample is lost.
inline bool draw_random_loss(double probability, RandomStream& random) {
  return random.bernoulli(probability);
}

}  // namespace ntvarm::wire
