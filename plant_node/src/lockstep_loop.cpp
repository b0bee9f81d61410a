// Lockstep: the plant steps only once it holds the command answering the current state, so a run is
// deterministic under any load; a step whose command does not come within the lockstep timeout is a missed
// period (the safe hold counts them).
#include <spdlog/spdlog.h>

#include "ntvarm/plant/plant.hpp"

namespace ntvarm::plant {

namespace {

std::chrono::nanoseconds to_ns(double seconds) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(seconds * 1e9));
}

}  // namespace

// The lockstep wait: up to the lockstep timeout for the command answering the current step. A controller
// cannot answer a state it never got, so a state write that failed is retried within the same timeout. A
// refused answer of the selected source ends the wait at once: the step is a missed period now (the hold
// engages after hold_after of them), not after the timeout.
bool Plant::await_command(const StopFlag& stop, bool written) {
  const auto deadline = Clock::now() + to_ns(o_.lockstep_timeout);
  while (!written && Clock::now() < deadline && !stop.requested()) written = write_state();
  if (!written) return false;
  refused_current_ = false;
  bool got = false;
  do {
    const CommandIntake::Taken taken = wait_and_take(deadline, true);
    got = taken.accepted;
    refused_current_ = !got && taken.refused_current;
  } while (!got && !refused_current_ && Clock::now() < deadline && !stop.requested());
  return got;
}

// The start of a lockstep run. A controller whose command writer we matched may not have matched our state
// writer yet when state 0 went out; its reader (volatile) then never gets it, and the run would begin with a
// missed period and not repeat. So state 0 is written again, the identical sample, every lockstep timeout
// until a command answers it or the start timeout passes. (A controller that got the first copy and answers
// both has its second answer counted as late.)
bool Plant::resend_first_state(const StopFlag& stop) {
  const auto give_up = Clock::now() + to_ns(o_.start_timeout);
  bool got = false;
  while (!got && !refused_current_ && Clock::now() < give_up && !stop.requested() && !stop_requested_) {
    ++start_resends_;
    got = await_command(stop, write_state());
  }
  spdlog::info("{}: state 0 written {} more times before {}", o_.node_name, start_resends_,
               got ? "a controller answered it" : "giving up");
  return got;
}

void Plant::run_lockstep(const StopFlag& stop) {
  for (; step_ < steps_ && !stop.requested() && !stop_requested_;) {
    if (paused_) wait_while_paused(stop);
    events_.apply_due(static_cast<double>(step_) * o_.dt, o_.dt, arm_);
    bool got = await_command(stop, publish_state());
    // A refused first command was answered: re-sending state 0 would only be refused again.
    if (!got && step_ == 0 && controllers_seen_ && !refused_current_) got = resend_first_state(stop);
    if (got) {
      command_arrived();
    } else {
      missed_period();
    }
    advance();
  }
  publish_state();  // the state after the last step, for the record
}

}  // namespace ntvarm::plant
