#include "ntvarm/wire/reordering.hpp"

#include <cmath>
#include <stdexcept>

#include "ntvarm/wire/random_loss.hpp"

namespace ntvarm::wire {

void validate(const ReorderParams& p) {
  validate_probability(p.probability, "reorder");
  if (!std::isfinite(p.gap) || p.gap <= 0.0)
    throw std::invalid_argument("reorder_gap must be finite and > 0");
}

}  // namespace ntvarm::wire
