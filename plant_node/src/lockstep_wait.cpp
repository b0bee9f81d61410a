// Lockstep: a step whose command has not come within the lockstep timeout. The command is a function of the
// run's inputs, so a late one is waited for: a controller stopped or starved on a loaded machine answers when
// it runs again, and the run is the same. It is not waited for when its source is gone by identity
// (CommandSourceWatch): then the step is a missed period if the source is started again later (a pause's
// rejoin) or, with no source configured, another command writer lives; otherwise the run fails at this
// step, naming the source. A source that lives but does not answer within lockstep_wait_limit fails the
// run as well. No outcome depends on when the timeout passed.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "ntvarm/node/saturating_seconds.hpp"
#include "ntvarm/plant/plant.hpp"

namespace ntvarm::plant {

// Holding command_mutex_ in the stepping thread, at command_deadline_ of the awaited step.
Plant::Overdue Plant::judge_overdue_step() {
  // A command the receive thread could not take while this thread held the lock.
  if (take_current_command()) return Overdue::answered;
  const auto now = Clock::now();
  const double waited = std::chrono::duration<double>(now - awaited_since_).count();
  if (const std::optional<CommandSourceWatch::Gone> gone = sources_.gone(intake_.last_source())) {
    const bool returns = CommandSourceWatch::rejoins_after(o_.pauses, step_, gone->node);
    const bool another = sources_.source().empty() && sources_.another_writer_lives(gone->node);
    if (returns || another) {
      if (gone->node != gone_reported_) {
        gone_reported_ = gone->node;
        spdlog::warn("{}: step {}: no command: its source '{}' is gone ({}); {}", o_.node_name, step_,
                     gone->node, gone->why,
                     returns ? "a later pause starts it again" : "another command writer may answer");
      }
      return Overdue::missed;
    }
    fail_lockstep("no command for step " + std::to_string(step_) + ": its source '" + gone->node +
                  "' is gone: " + gone->why);
    return Overdue::failed;
  }
  const std::string& awaited = !sources_.source().empty() ? sources_.source() : intake_.last_source();
  if (waited >= o_.lockstep_wait_limit) {
    fail_lockstep(
        fmt::format("no command for step {} after {} s (lockstep_wait_limit) although its source {} lives",
                    step_, o_.lockstep_wait_limit,
                    awaited.empty() ? std::string("(any command writer)") : sources_.describe(awaited)));
    return Overdue::failed;
  }
  if (long_wait_step_ != step_) {
    long_wait_step_ = step_;
    ++long_waits_;
    next_wait_note_ = awaited_since_ + std::chrono::seconds(1);
  }
  longest_wait_s_ = std::max(longest_wait_s_, waited);
  if (now >= next_wait_note_) {
    spdlog::warn("{}: step {}: still waiting for its command after {:.1f} s; its source {} lives",
                 o_.node_name, step_, waited,
                 awaited.empty() ? std::string("?") : sources_.describe(awaited));
    next_wait_note_ = now + std::chrono::seconds(2);
  }
  command_deadline_ = std::min(now + node::seconds_to_ns(o_.lockstep_timeout),
                               awaited_since_ + node::seconds_to_ns(o_.lockstep_wait_limit));
  return Overdue::wait;
}

// The run stops at the current step (not taken): the summary says why, and the launcher fails the run.
void Plant::fail_lockstep(const std::string& why) {
  if (lockstep_failure_.empty()) lockstep_failure_ = why;
  spdlog::error("{}: lockstep: {}; the run stops", o_.node_name, why);
  stop_requested_ = true;
}

}  // namespace ntvarm::plant
