// Additive measurement noise on the wire for joint states: q_i += n_q,i and qd_i += n_qd,i, every channel
// independent, uniform on [-a, a] or normal with standard deviation a. Only the measured fields are touched;
// the noise-free q_true, qd_true of a JointState stay as the plant sent them.
#pragma once

#include <span>

#include "ntvarm/wire/distribution.hpp"
#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

struct NoiseParams {
  double q = 0.0;   // rad (half-width or standard deviation)
  double qd = 0.0;  // rad/s
  Distribution distribution = Distribution::uniform;

  bool active() const { return q > 0.0 || qd > 0.0; }

  bool operator==(const NoiseParams&) const = default;
};

/// Throws std::invalid_argument when an amplitude is negative or not finite.
void validate(const NoiseParams& params);

/// Adds noise in place; draws q.size() + qd.size() values (q first) when active, none otherwise. Returns
/// whether noise was added.
bool add_state_noise(const NoiseParams& params, std::span<double> q, std::span<double> qd,
                     RandomStream& random);

}  // namespace ntvarm::wire
