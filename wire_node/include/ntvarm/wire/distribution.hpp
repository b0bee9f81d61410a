// The shape of a random spread around a nominal value (delay jitter, measurement noise on the wire).
#pragma once

#include <string>
#include <string_view>

#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

enum class Distribution {
  uniform,  // uniform on [-width, width]   (netem's default jitter)
  normal,   // normal with standard deviation width
};

/// "uniform" or "normal"; throws std::invalid_argument naming `key` for anything else.
Distribution parse_distribution(std::string_view name, std::string_view key);
std::string to_string(Distribution distribution);

/// One zero-mean draw of the given width (one or, for normal, half a Box-Muller pair of uniform draws).
double centered_draw(Distribution distribution, double width, RandomStream& random);

/// Standard deviation of centered_draw: width / sqrt(3) (uniform) or width (normal).
double centered_stddev(Distribution distribution, double width);

}  // namespace ntvarm::wire
