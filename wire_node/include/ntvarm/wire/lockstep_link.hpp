// A link in lockstep: what the far side receives for step k, as a function of the inputs up to step k.
//
// The plant publishes JointState(k) and waits for JointCommand(k), so a link cannot hold a sample back in
// time; instead every input sample j gets an arrival step a_j = j + round(delay_j / dt) (its drawn delay,
// reordering hold-back included) unless it is lost, and the output for step k is what a receiver that keeps
// the latest sample would hold at step k:
//  - the sample that arrived last by step k (order of arrival (a_j, j)), when one arrived at step k:
//    re-stamped for step k; `delayed` when it is older than k (j < k), `reordered` when it is older than a
//    sample delivered before it. Others arriving at the same step are superseded (never delivered).
//  - nothing arrived at step k (a lost sample, or the gap a jump in the delay leaves): the last delivered
//    content again, `stale` (zero-order hold: what a real plant or controller does with a missing sample).
//  - nothing delivered yet (k < d for a delay of d steps, or the first samples lost): the first input's
//    content, `initial` (the state the run started from; for commands the first command sent).
// With a constant delay of d steps the far side sees the content of step k - d at step k. Exactly one
// output per input step, always, so the lockstep never waits on the link, and the outputs depend only on
// the inputs and the fates (seeded): runs with the same seed repeat exactly.
#pragma once

#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "ntvarm/wire/impairment_chain.hpp"

namespace ntvarm::wire {

template <class Payload>
class LockstepLink {
 public:
  struct Delivery {
    const Payload* content = nullptr;  // valid until the next call of step()
    std::uint64_t content_step = 0;    // the input step the content came from
    bool initial = false, stale = false, delayed = false, reordered = false;
    int copies = 1;              // 2: write it twice (duplicated); held and initial outputs: 1
    std::size_t superseded = 0;  // inputs that arrived at this step and were not delivered
  };

  /// dt > 0: converts the fate's delay [s] into whole steps (rounded to nearest).
  explicit LockstepLink(double dt) : dt_(dt) {
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("LockstepLink: dt must be > 0");
  }

  /// The whole steps a delay stands for.
  std::uint64_t delay_steps(double delay) const {
    return static_cast<std::uint64_t>(std::llround(std::max(0.0, delay) / dt_));
  }

  /// The input of step k (greater than every earlier input step; throws std::invalid_argument otherwise)
  /// and its fate; returns the output for step k.
  Delivery step(std::uint64_t k, Payload payload, const InputFate& fate) {
    return step_swapping(k, payload, fate);
  }

  /// step() for a payload the caller keeps: it is moved from, or, when it arrives at once and replaces the
  /// content delivered before, swapped with that content, which the caller gets back to reuse its buffers.
  Delivery step_swapping(std::uint64_t k, Payload& payload, const InputFate& fate) {
    if (last_input_ && k <= *last_input_) {
      throw std::invalid_argument("LockstepLink: input step " + std::to_string(k) + " is not after " +
                                  std::to_string(*last_input_));
    }
    last_input_ = k;
    if (!initial_) initial_.emplace(k, payload);
    Delivery d;
    if (fate.delivered() && pending_.empty() && delay_steps(fate.delay) == 0) {
      // Arrives at once and nothing else is on its way: the general path below would deliver it alone.
      d.copies = fate.copies;
      if (last_) {
        last_->first = k;
        using std::swap;
        swap(last_->second, payload);
      } else {
        last_.emplace(k, std::move(payload));
      }
      newest_delivered_ = k;  // later than every earlier input
      d.content = &last_->second;
      d.content_step = k;
      return d;
    }
    if (fate.delivered())
      pending_.emplace(std::make_pair(k + delay_steps(fate.delay), k),
                       Entry{std::move(payload), fate.copies});

    // Every pending sample with a_j <= k arrives now (earlier ones were taken at their own step).
    auto end = pending_.upper_bound(std::make_pair(k, UINT64_MAX));
    if (end != pending_.begin()) {
      const auto newest = std::prev(end);
      d.superseded = static_cast<std::size_t>(std::distance(pending_.begin(), newest));
      const std::uint64_t j = newest->first.second;
      d.reordered = newest_delivered_ && j < *newest_delivered_;
      d.copies = newest->second.copies;
      last_.emplace(j, std::move(newest->second.payload));
      newest_delivered_ = newest_delivered_ ? std::max(*newest_delivered_, j) : j;
      pending_.erase(pending_.begin(), end);
      d.content = &last_->second;
      d.content_step = j;
    } else if (last_) {
      d.stale = true;
      d.content = &last_->second;
      d.content_step = last_->first;
    } else {
      d.initial = true;
      d.content = &initial_->second;
      d.content_step = initial_->first;
    }
    d.delayed = d.content_step < k;
    return d;
  }

  std::size_t pending() const { return pending_.size(); }

 private:
  struct Entry {
    Payload payload;
    int copies = 1;
  };
  double dt_;
  std::map<std::pair<std::uint64_t, std::uint64_t>, Entry> pending_;  // by (arrival step, input step)
  std::optional<std::pair<std::uint64_t, Payload>> initial_, last_;   // (input step, content)
  std::optional<std::uint64_t> last_input_, newest_delivered_;
};

}  // namespace ntvarm::wire
