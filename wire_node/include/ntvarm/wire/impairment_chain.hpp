// The impairments of one relay applied to one stream of samples (one robot's samples on one topic, in one
// direction), in the order tc netem applies them: rate limit, loss (independent, then burst), duplication,
// delay with jitter and the reordering hold-back. Noise is applied to the content separately
// (add_noise), by whoever knows the message's fields.
//
// Determinism: every impairment draws from its own RandomStream (seeded from the run's seed and
// "<label>/<impairment>"), and every input consumes the same number of draws from each stream whatever the
// outcome and the settings in force (a lost sample still draws its delay). So the k-th input of a stream
// always meets the same random numbers, and a change of one setting at run time leaves the others' draws
// where they were.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "ntvarm/wire/gilbert_elliott.hpp"
#include "ntvarm/wire/impairment_settings.hpp"
#include "ntvarm/wire/random_stream.hpp"
#include "ntvarm/wire/rate_limit.hpp"

namespace ntvarm::wire {

/// What happens to one input sample.
struct InputFate {
  bool rate_limited = false;  // refused by the rate limit (never delivered)
  bool lost = false;          // lost by random or burst loss (never delivered)
  int copies = 1;             // 2: duplicated
  double delay = 0.0;         // s: drawn delay plus the reordering hold-back
  bool held_back = false;     // the reordering hold-back was added

  bool delivered() const { return !rate_limited && !lost; }
};

class ImpairmentChain {
 public:
  /// Throws std::invalid_argument when the settings are invalid.
  ImpairmentChain(const ImpairmentSettings& settings, std::uint64_t seed, std::string_view label);

  /// New settings from the next input on; random streams and the burst-loss state carry on.
  void reconfigure(const ImpairmentSettings& settings);
  const ImpairmentSettings& settings() const { return settings_; }

  /// The fate of the next input, arriving at time t [s] (non-decreasing; the rate limit's clock).
  InputFate decide(double t);

  /// Adds the configured noise to a joint state's measured fields; returns whether it did (draws only when
  /// noise is on).
  bool add_noise(std::span<double> q, std::span<double> qd);

 private:
  ImpairmentSettings settings_;
  RandomStream loss_random_, burst_random_, duplicate_random_, delay_random_, reorder_random_, noise_random_;
  GilbertElliott burst_;
  TokenBucket bucket_;
};

}  // namespace ntvarm::wire
