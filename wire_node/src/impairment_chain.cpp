#include "ntvarm/wire/impairment_chain.hpp"

#include "ntvarm/wire/delay_model.hpp"
#include "ntvarm/wire/duplication.hpp"
#include "ntvarm/wire/random_loss.hpp"
#include "ntvarm/wire/reordering.hpp"
#include "ntvarm/wire/state_noise.hpp"

namespace ntvarm::wire {

namespace {

RandomStream stream(std::uint64_t seed, std::string_view label, std::string_view what) {
  return RandomStream(derive_seed(seed, std::string(label) + "/" + std::string(what)));
}

}  // namespace

ImpairmentChain::ImpairmentChain(const ImpairmentSettings& settings, std::uint64_t seed,
                                 std::string_view label)
    : settings_(settings),
      loss_random_(stream(seed, label, "loss")),
      burst_random_(stream(seed, label, "burst")),
      duplicate_random_(stream(seed, label, "duplicate")),
      delay_random_(stream(seed, label, "delay")),
      reorder_random_(stream(seed, label, "reorder")),
      noise_random_(stream(seed, label, "noise")) {
  settings_.validate();
}

void ImpairmentChain::reconfigure(const ImpairmentSettings& settings) {
  settings.validate();
  settings_ = settings;
}

InputFate ImpairmentChain::decide(double t) {
  InputFate f;
  // Every stream is drawn from for every input (see the header).
  const bool random_loss = draw_random_loss(settings_.loss, loss_random_);
  const bool burst_loss = burst_.lose(settings_.burst, burst_random_);
  f.copies = draw_copies(settings_.duplicate, duplicate_random_);
  const double delay = draw_delay(settings_.delay, delay_random_);
  const double extra = draw_reorder_extra(settings_.reorder, reorder_random_);
  f.rate_limited = !bucket_.admit(settings_.rate, t);
  f.lost = !f.rate_limited && (random_loss || burst_loss);
  f.delay = delay + extra;
  f.held_back = extra > 0.0;
  if (!f.delivered()) f.copies = 0;
  return f;
}

bool ImpairmentChain::add_noise(std::span<double> q, std::span<double> qd) {
  return add_state_noise(settings_.noise, q, qd, noise_random_);
}

}  // namespace ntvarm::wire
