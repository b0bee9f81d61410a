// Lockstep: a pause the plant's configuration names (step_pause.hpp). Before the step the plant stops, says
// so (PlantStatus paused at that step) and waits for a SIM_RESUME. A node restarted meanwhile is a new
// participant under the old name, and the dead one stays matched until discovery drops it (the lease): so
// the plant goes on only once its own endpoints matched a participant of that name it had not matched when
// the pause began. The state of the step then reaches the new reader, and its answer this side's reader.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <set>
#include <thread>

#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/plant/plant.hpp"

namespace ntvarm::plant {

namespace {

using Guid = std::array<std::uint8_t, 16>;

bool named(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

}  // namespace

bool Plant::pause_due() {
  while (next_pause_ < o_.pauses.size() && o_.pauses[next_pause_].step < step_) ++next_pause_;
  return next_pause_ < o_.pauses.size() && o_.pauses[next_pause_].step == step_;
}

void Plant::take_pause(const StopFlag& stop) {
  ++step_pauses_;
  const StepPause& pause = o_.pauses[next_pause_++];
  pause_before_step(pause, stop);
  sources_.pause_taken(pause);
}

void Plant::pause_before_step(const StepPause& pause, const StopFlag& stop) {
  node::WriterNames names(bus_.participant);
  const auto state_readers = [&] { return bus_.state_writer.matched_reader_participants(); };
  const auto command_writers = [&] { return bus_.command_reader.matched_writer_participants(); };
  std::set<Guid> before;
  for (const auto& g : state_readers()) before.insert(g);
  for (const auto& g : command_writers()) before.insert(g);

  paused_ = true;
  spdlog::info("{}: paused before step {} (a fault step; waiting for SIM_RESUME)", o_.node_name, pause.step);
  publish_status();
  wait_while_paused(stop);

  // Whether `matched` holds a participant called `node` that was not matched before the pause.
  const auto has_new = [&](const std::vector<Guid>& matched, const std::string& node) {
    return std::any_of(matched.begin(), matched.end(), [&](const Guid& g) {
      return before.count(g) == 0 && names.participant_name(g) == node;
    });
  };
  const auto missing = [&] {
    std::vector<std::string> out;
    for (const std::string& n : pause.rejoin) {
      if (named(o_.state_readers, n) && !has_new(state_readers(), n)) out.push_back(n + " (state reader)");
      if (named(o_.command_writers, n) && !has_new(command_writers(), n))
        out.push_back(n + " (command writer)");
    }
    return out;
  };
  const auto until =
      Clock::now() + std::chrono::nanoseconds(static_cast<std::int64_t>(o_.start_timeout * 1e9));
  std::vector<std::string> left = missing();
  while (!left.empty() && Clock::now() < until && !stop.requested() && !stop_requested_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    left = missing();
  }
  if (!left.empty() && !stop.requested() && !stop_requested_) {
    ++rejoin_timeouts_;
    spdlog::error("{}: before step {}: no match with the restarted {} after {} s; going on without it",
                  o_.node_name, pause.step, left.front(), o_.start_timeout);
  }
}

}  // namespace ntvarm::plant
