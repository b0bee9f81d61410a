#include "ntvarm/wire/gilbert_elliott.hpp"

#include <stdexcept>

#include "ntvarm/wire/random_loss.hpp"

namespace ntvarm::wire {

double GilbertElliottParams::stationary_loss() const {
  if (!enabled()) return 0.0;
  return (exit * loss_good + enter * loss_bad) / (enter + exit);
}

void validate(const GilbertElliottParams& p) {
  validate_probability(p.enter, "burst_enter");
  validate_probability(p.exit, "burst_exit");
  validate_probability(p.loss_good, "burst_loss_good");
  validate_probability(p.loss_bad, "burst_loss_bad");
  if (p.enter > 0.0 && p.exit == 0.0) {
    throw std::invalid_argument(
        "burst_exit must be > 0 when burst_enter > 0 (the bad state would never end)");
  }
}

bool GilbertElliott::lose(const GilbertElliottParams& p, RandomStream& random) {
  const double loss_draw = random.uniform01();
  const double move_draw = random.uniform01();
  if (!p.enabled()) {
    bad_ = false;
    return false;
  }
  const bool lost = loss_draw < (bad_ ? p.loss_bad : p.loss_good);
  bad_ = bad_ ? !(move_draw < p.exit) : move_draw < p.enter;
  return lost;
}

}  // namespace ntvarm::wire
