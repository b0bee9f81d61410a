// Lockstep: the plant steps only once it holds the command answering the current state, so a run is
// deterministic under any load. A step whose command has not come within the lockstep timeout is waited for
// on while its source lives, and is a missed period (the safe hold counts them) only when the source is gone
// and comes back or another may answer; otherwise the run fails (lockstep_wait.cpp).
#include <spdlog/spdlog.h>

#include <exception>
#include <mutex>

#include "ntvarm/node/saturating_seconds.hpp"
#include "ntvarm/plant/plant.hpp"

namespace ntvarm::plant {

namespace {

std::chrono::nanoseconds to_ns(double seconds) { return node::seconds_to_ns(seconds); }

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

// A step's end: its command arrived (or it is a missed period), then the arm moves on.
void Plant::finish_step(bool got) {
  if (got) {
    command_arrived();
  } else {
    missed_period();
  }
  advance();
}

// Step 0 (with its start-up resends) runs in this thread; from step 1 on, run_lockstep_steps.
void Plant::run_lockstep(const StopFlag& stop) {
  if (step_ < steps_ && !stop.requested() && !stop_requested_) {
    if (pause_due()) take_pause(stop);
    if (paused_) wait_while_paused(stop);
  }
  if (step_ < steps_ && !stop.requested() && !stop_requested_) {
    events_.apply_due(static_cast<double>(step_) * o_.dt, o_.dt, arm_);
    bool got = await_command(stop, publish_state());
    // A refused first command was answered: re-sending state 0 would only be refused again.
    if (!got && step_ == 0 && controllers_seen_ && !refused_current_) got = resend_first_state(stop);
    finish_step(got);
  }
  run_lockstep_steps(stop);
  publish_state();  // the state after the last step, for the record
}

// The command answering the awaited step is taken in DDS's receive thread (the command reader's listener),
// which finishes the step and starts the next one (its events, its state) itself: the loop's hop back to the
// plant wakes no thread. This thread keeps what is not a command: the lockstep timeout (a missed period),
// control requests and events, a pause, a state write that failed, a stop and the end of the run; the
// receive thread hands the step back to it for those (receive_steps_ false, the waitset woken). Both hold
// command_mutex_ while they touch the plant, so a step computes the same whichever thread runs it.
void Plant::run_lockstep_steps(const StopFlag& stop) {
  stop_ = &stop;
  const CommandsInReceiveThread listener(bus_, [this] { lockstep_command_in_receive_thread(); });
  std::unique_lock lock(command_mutex_);
  const auto unlocked = [&lock](auto&& f) {
    lock.unlock();
    f();
    lock.lock();
  };
  const auto ends = [&] { return step_ >= steps_ || stop.requested() || stop_requested_; };
  for (;;) {
    if (!receive_steps_) {
      // This thread's turn: start the step (unless the receive thread started it and only its write failed).
      if (!state_write_failed_) {
        if (ends()) break;
        // The receive thread does nothing while this thread has the step, so the pause needs no lock (a
        // command or a listener call must not wait for it).
        if (pause_due()) unlocked([&] { take_pause(stop); });
        while (paused_ && !ends()) {
          unlocked([&] { bus_.pause_waitset.wait(std::chrono::milliseconds(50)); });
          take_control();
        }
        if (ends()) break;
        events_.apply_due(static_cast<double>(step_) * o_.dt, o_.dt, arm_);
        prepare_state();
      }
      state_write_failed_ = false;
      // A controller cannot answer a state it never got: a failed write is retried within the timeout.
      const auto deadline = Clock::now() + to_ns(o_.lockstep_timeout);
      bool written = write_state();
      while (!written && Clock::now() < deadline && !stop.requested()) written = write_state();
      if (!written) {
        finish_step(false);
        continue;
      }
      await_from(deadline - to_ns(o_.lockstep_timeout));
      receive_steps_ = true;
      // Commands that came while this thread had the step: the listener left them to it.
      take_current_command();
      continue;
    }
    const auto until = command_deadline_;
    unlocked([&] { bus_.waitset.wait(until - Clock::now()); });
    take_control();
    take_events();
    if (!receive_steps_) continue;
    // The receive thread still waits for the step's command (command_deadline_ moves with each step it
    // starts): a stop makes it a missed period here; at the lockstep timeout the source is asked after.
    if (stop.requested()) {
      receive_steps_ = false;
      finish_step(false);
    } else if (Clock::now() >= command_deadline_) {
      const Overdue overdue = judge_overdue_step();
      if (overdue == Overdue::missed || overdue == Overdue::failed) receive_steps_ = false;
      if (overdue == Overdue::missed) finish_step(false);
    }
  }
  receive_steps_ = false;
  stop_ = nullptr;
}

void Plant::lockstep_command_in_receive_thread() {
  // Nothing may leave a DDS callback.
  try {
    const std::lock_guard lock(command_mutex_);
    if (!receive_steps_) return;  // the stepping thread has the step; it takes what waits when it is done
    const std::uint64_t before = intake_.applied();
    if (take_current_command()) receive_thread_commands_ += intake_.applied() - before;
  } catch (const std::exception& e) {
    spdlog::error("{}: taking a command: {}", o_.node_name, e.what());
    receive_steps_ = false;
    bus_.waitset.wake();
  }
}

// Holding command_mutex_ while the receive thread has the step: takes the waiting commands; when one answers
// the awaited step (or the selected source's answer was refused: a missed period at once), finishes the step
// and starts the next one, unless the stepping thread must (then it is woken). Returns whether the step
// was finished.
bool Plant::take_current_command() {
  const CommandIntake::Taken taken = take_commands(true);
  if (!taken.accepted && !taken.refused_current) return false;
  refused_current_ = !taken.accepted;
  finish_step(taken.accepted);
  if (step_ >= steps_ || stop_->requested() || stop_requested_ || paused_ || pause_due()) {
    receive_steps_ = false;
    bus_.waitset.wake();
    return true;
  }
  events_.apply_due(static_cast<double>(step_) * o_.dt, o_.dt, arm_);
  prepare_state();
  if (!write_state()) {
    receive_steps_ = false;
    state_write_failed_ = true;
    bus_.waitset.wake();
    return true;
  }
  await_from(Clock::now());
  return true;
}

// The awaited step's state went out at `written`: its command is due within the lockstep timeout.
void Plant::await_from(Clock::time_point written) {
  awaited_since_ = written;
  command_deadline_ = written + to_ns(o_.lockstep_timeout);
}

}  // namespace ntvarm::plant
