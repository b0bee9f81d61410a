// Realtime: the plant is paced by the wall clock, one state per period, and applies the latest valid command
// at the end of each period (zero-order hold). The commands are taken in DDS's receive thread as they arrive
// (no wake-up of and switch to the stepping thread on the loop's last hop); the stepping thread steps the arm
// and publishes the state, holding command_mutex_ except while it sleeps and while it writes the state (at
// PlantOptions::state_write_priority, so that the wire and then the controller run as soon as the state
// reaches them).
#include <spdlog/spdlog.h>
#include <time.h>

#include <cerrno>
#include <exception>
#include <mutex>

#include "ntvarm/node/wall_clock.hpp"
#include "ntvarm/plant/plant.hpp"

namespace ntvarm::plant {

namespace {

// Sleeps until an absolute time on the steady clock (CLOCK_MONOTONIC in libstdc++): no drift from computing a
// relative interval, and a signal does not shorten it.
void sleep_until(std::chrono::steady_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

void Plant::take_commands_in_receive_thread() {
  // Nothing may leave a DDS callback.
  try {
    const std::lock_guard lock(command_mutex_);
    const std::uint64_t before = intake_.applied();
    const CommandIntake::Taken t = take_commands(false);
    received_ = t.accepted || received_;
    receive_thread_commands_ += intake_.applied() - before;
    if (t.answers_current) {
      answered_current_ = true;
      write_priority_.command_answered();
    }
  } catch (const std::exception& e) {
    spdlog::error("{}: taking a command: {}", o_.node_name, e.what());
  }
}

void Plant::run_realtime(const StopFlag& stop) {
  write_priority_.bind_to_calling_thread();
  const CommandsInReceiveThread listener(bus_, [this] { take_commands_in_receive_thread(); });
  std::unique_lock lock(command_mutex_);
  const auto unlocked = [&lock](auto&& f) {
    lock.unlock();
    f();
    lock.lock();
  };
  const auto write_state_at_its_priority = [this] { write_priority_.write([this] { write_state(); }); };
  schedule_.start(Clock::now());
  prepare_state();
  unlocked(write_state_at_its_priority);
  for (; step_ < steps_ && !stop.requested() && !stop_requested_;) {
    // Commands arriving during the period: the latest valid one is applied at its end (zero-order hold).
    // Control requests and plant events are taken then too: they act at a step boundary anyway.
    unlocked([&] { sleep_until(schedule_.period_end()); });
    take_control();
    take_events();
    if (!answered_current_) ++answers_after_period_end_;
    answered_current_ = false;
    const bool got = take_commands(false).accepted || received_;  // any the listener has not seen yet
    received_ = false;
    if (got) {
      command_arrived();
    } else {
      schedule_.missed_period(step_, state_.wall_time_ns(), wall_time_ns());
      missed_period();
    }
    if (paused_) {
      unlocked([&] { wait_while_paused(stop); });
      schedule_.restart(Clock::now());  // a pause restarts the schedule; it is not a deadline miss
    }
    events_.apply_due(static_cast<double>(step_) * o_.dt, o_.dt, arm_);
    advance();
    prepare_state();
    // When the state went out: the write itself returns only after the loop's hops it set off, which
    // preempt this thread.
    const auto now = Clock::now();
    const std::int64_t now_wall = wall_time_ns();  // the miss window ends here, not after the write
    unlocked(write_state_at_its_priority);
    schedule_.state_published(step_, now, now_wall);
  }
}

}  // namespace ntvarm::plant
