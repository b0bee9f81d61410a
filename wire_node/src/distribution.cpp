#include "ntvarm/wire/distribution.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::wire {

Distribution parse_distribution(std::string_view name, std::string_view key) {
  if (name == "uniform") return Distribution::uniform;
  if (name == "normal" || name == "gaussian") return Distribution::normal;
  throw std::invalid_argument(std::string(key) + ": unknown distribution '" + std::string(name) +
                              "' (uniform, normal)");
}

std::string to_string(Distribution distribution) {
  return distribution == Distribution::uniform ? "uniform" : "normal";
}

double centered_draw(Distribution distribution, double width, RandomStream& random) {
  return width * (distribution == Distribution::uniform ? random.uniform_symmetric() : random.normal());
}

double centered_stddev(Distribution distribution, double width) {
  return distribution == Distribution::uniform ? width / std::sqrt(3.0) : width;
}

}  // namespace ntvarm::wire
