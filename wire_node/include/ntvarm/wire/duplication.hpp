// Duplication (tc netem's "duplicate P"): a sample that gets through is delivered twice with probability P,
// the copy right after the original (same content, same due time).
#pragma once

#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

/// 1 or 2 copies (one draw).
inline int draw_copies(double probability, RandomStream& random) {
  return random.bernoulli(probability) ? 2 : 1;
}

}  // namespace ntvarm::wire
