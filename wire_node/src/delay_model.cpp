#include "ntvarm/wire/delay_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ntvarm::wire {

namespace {

// First and second moments of max(0, X).
struct Moments {
  double first = 0.0, second = 0.0;
};

Moments clipped_moments(const DelayParams& p) {
  const double mu = p.delay, w = p.jitter;
  if (w == 0.0) return {mu, mu * mu};
  if (p.distribution == Distribution::uniform) {
    const double a = mu - w, b = mu + w;
    if (a >= 0.0) return {mu, mu * mu + w * w / 3.0};
    // Mass (-a)/(b-a) sits at 0; the rest is uniform on [0, b].
    return {b * b / (2.0 * (b - a)), b * b * b / (3.0 * (b - a))};
  }
  // Normal N(mu, w^2) clipped at 0: E = mu Phi(z) + w phi(z), E2 = (mu^2 + w^2) Phi(z) + mu w phi(z), z =
  // mu/w.
  const double z = mu / w;
  const double phi = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
  const double Phi = 0.5 * std::erfc(-z / std::numbers::sqrt2);
  return {mu * Phi + w * phi, (mu * mu + w * w) * Phi + mu * w * phi};
}

}  // namespace

void validate(const DelayParams& p) {
  if (!std::isfinite(p.delay) || p.delay < 0.0) throw std::invalid_argument("delay must be finite and >= 0");
  if (!std::isfinite(p.jitter) || p.jitter < 0.0)
    throw std::invalid_argument("jitter must be finite and >= 0");
}

double draw_delay(const DelayParams& params, RandomStream& random) {
  return std::max(0.0, params.delay + centered_draw(params.distribution, params.jitter, random));
}

double clipped_mean(const DelayParams& params) { return clipped_moments(params).first; }

double clipped_stddev(const DelayParams& params) {
  const Moments m = clipped_moments(params);
  return std::sqrt(std::max(0.0, m.second - m.first * m.first));
}

}  // namespace ntvarm::wire
