#include "ntvarm/wire/random_loss.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ntvarm::wire {

void validate_probability(double p, const char* key) {
  if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
    throw std::invalid_argument(std::string(key) + " must be a probability in [0, 1] (got " +
                                std::to_string(p) + ")");
  }
}

}  // namespace ntvarm::wire
