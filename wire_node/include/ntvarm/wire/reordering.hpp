// Reordering: with probability P a sample is held back by an extra `gap` on top of its delay, so the samples
// sent within `gap` after it overtake it and it arrives out of order (the effect of tc netem's "reorder",
// stated as what it does to the order). Jitter larger than the sample period reorders too; both are counted
// the same way (an output older than one already delivered).
#pragma once

#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

struct ReorderParams {
  double probability = 0.0;
  double gap = 0.002;  // s, > 0 (lockstep: rounded to whole steps)

  bool operator==(const ReorderParams&) const = default;
};

/// Throws std::invalid_argument for a probability outside [0, 1] or a gap that is not finite and > 0.
void validate(const ReorderParams& params);

/// The extra delay of one sample: gap or 0 (one draw).
inline double draw_reorder_extra(const ReorderParams& params, RandomStream& random) {
  return random.bernoulli(params.probability) ? params.gap : 0.0;
}

}  // namespace ntvarm::wire
