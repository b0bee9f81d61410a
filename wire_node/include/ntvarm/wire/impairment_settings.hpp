// Everything one relay does to its traffic, and its text form "key=value,key=value" shared by the command
// line, the YAML configuration, the WireControl message and `ntv wire set`.
//
// Keys (defaults: no impairment):
//   delay=D, jitter=J           added delay max(0, D + draw), the draw uniform on [-J, J] or normal (std J)
//   distribution=uniform|normal the jitter's distribution
//   loss=P                      independent loss
//   burst_enter=P, burst_exit=R Gilbert-Elliott burst loss: P(good -> bad), P(bad -> good) per sample
//   burst_loss_good=L, burst_loss_bad=L  loss probability in each state (defaults 0 and 1)
//   duplicate=P                 a delivered sample is delivered twice
//   reorder=P, reorder_gap=G    a sample is held back by G more (default 2 ms)
//   noise_q=A, noise_qd=A       JointState only: additive noise on q [rad], qd [rad/s]
//   noise_distribution=uniform|normal
//   rate=R, rate_burst=B        token bucket: R samples per second, depth B (default 1); 0 = unlimited
// Durations: seconds ("0.002"), or with a unit: "2ms", "500us", "0.002s", "5steps" (5 dt). Probabilities:
// "0.05" or "5%". Separators: commas or spaces. "none" resets to no impairment.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ntvarm/wire/delay_model.hpp"
#include "ntvarm/wire/gilbert_elliott.hpp"
#include "ntvarm/wire/rate_limit.hpp"
#include "ntvarm/wire/reordering.hpp"
#include "ntvarm/wire/state_noise.hpp"

namespace ntvarm::wire {

struct ImpairmentSettings {
  DelayParams delay;
  double loss = 0.0;
  GilbertElliottParams burst;
  double duplicate = 0.0;
  ReorderParams reorder;
  NoiseParams noise;
  RateLimitParams rate;

  /// Whether anything is done to the traffic.
  bool any() const;
  /// Whether anything other than noise is set (the part that needs a step or a time to act on).
  bool any_besides_noise() const;
  /// Throws std::invalid_argument naming the offending key.
  void validate() const;
  /// Canonical text of the settings that differ from the defaults ("none" when nothing is set); durations in
  /// seconds. apply_settings(ImpairmentSettings{}, to_text()) gives these settings back.
  std::string to_text() const;

  bool operator==(const ImpairmentSettings&) const = default;
};

/// The keys above, in that order.
const std::vector<std::string>& setting_keys();

/// A duration: seconds, or a number with the unit s, ms, us or steps (times dt). Throws std::invalid_argument
/// naming `key` for anything else or a negative value.
double parse_duration(std::string_view text, double dt, std::string_view key);
/// A probability "0.05" or "5%", in [0, 1]; throws std::invalid_argument naming `key`.
double parse_probability(std::string_view text, std::string_view key);

/// Sets one key; throws std::invalid_argument naming the key (unknown keys list the known ones).
void apply_setting(ImpairmentSettings& settings, std::string_view key, std::string_view value, double dt);
/// Applies "key=value,key=value ..." in order and validates the result; on error `settings` is unchanged.
void apply_settings(ImpairmentSettings& settings, std::string_view text, double dt);

}  // namespace ntvarm::wire
