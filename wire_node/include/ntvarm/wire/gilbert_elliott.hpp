// Burst loss by the Gilbert-Elliott model (tc netem's "loss gemodel p r 1-h 1-k"): a two-state Markov chain
// per sample, good and bad, each with its own loss probability. A sample is lost with the loss probability
// of the current state; then the chain moves (good -> bad with probability `enter`, bad -> good with
// `exit`). The chain starts in the good state. In the long run the bad state holds a fraction
// enter / (enter + exit) of the samples, so the loss rate is
//   loss = (exit * loss_good + enter * loss_bad) / (enter + exit),
// and a stay in the bad state lasts 1 / exit samples on average (geometric): with loss_bad = 1 and
// loss_good = 0, losses come in bursts of mean length 1 / exit.
#pragma once

#include "ntvarm/wire/random_stream.hpp"

namespace ntvarm::wire {

struct GilbertElliottParams {
  double enter = 0.0;  // P(good -> bad) per sample; 0 switches the model off
  double exit = 1.0;   // P(bad -> good) per sample, > 0 when enter > 0
  double loss_good = 0.0;
  double loss_bad = 1.0;

  bool enabled() const { return enter > 0.0; }
  /// The long-run loss rate (formula above); 0 when disabled.
  double stationary_loss() const;
  /// Mean number of consecutive samples in the bad state.
  double mean_bad_run() const { return 1.0 / exit; }

  bool operator==(const GilbertElliottParams&) const = default;
};

/// Throws std::invalid_argument for a probability outside [0, 1] or exit = 0 with enter > 0.
void validate(const GilbertElliottParams& params);

class GilbertElliott {
 public:
  /// Two draws per call (the loss, then the transition), also when disabled, so the stream's k-th draws
  /// always belong to the k-th sample.
  bool lose(const GilbertElliottParams& params, RandomStream& random);
  bool in_bad_state() const { return bad_; }

 private:
  bool bad_ = false;
};

}  // namespace ntvarm::wire
