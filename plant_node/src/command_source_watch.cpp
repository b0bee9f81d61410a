#include "ntvarm/plant/command_source_watch.hpp"

#include <algorithm>
#include <utility>

namespace ntvarm::plant {

CommandSourceWatch::CommandSourceWatch(const transport::Participant& participant, std::string run_id,
                                       std::string source, std::vector<std::string> command_writers,
                                       const std::vector<std::string>& relays)
    : directory_(participant),
      run_id_(std::move(run_id)),
      source_(std::move(source)),
      command_writers_(std::move(command_writers)) {
  for (const std::string& w : command_writers_) {
    if (std::find(relays.begin(), relays.end(), w) != relays.end()) relays_.push_back(w);
  }
}

void CommandSourceWatch::pause_taken(const StepPause& pause) {
  for (const std::string& n : pause.stops) stopped_.insert(n);
  for (const std::string& n : pause.rejoin) stopped_.erase(n);
}

std::optional<std::string> CommandSourceWatch::why_gone(const std::string& node) {
  if (stopped_.count(node) != 0) return "the launcher stopped it at a pause (a scenario fault)";
  const std::optional<node::Peer> p = directory_.find(node, run_id_);
  // A node that never announced itself here cannot be judged by identity: it is waited for (up to the
  // wait limit).
  if (!p) return std::nullopt;
  if (!p->alive) return "its status has no writer any more (it ended, or discovery lost its participant)";
  if (p->state == ntvarm_msg_NODE_FAILED) return "it announced FAILED (" + p->detail + ")";
  return std::nullopt;
}

std::optional<CommandSourceWatch::Gone> CommandSourceWatch::gone(const std::string& last_source) {
  directory_.update();
  const std::string& awaited = source_.empty() ? last_source : source_;
  if (awaited.empty()) {
    std::optional<Gone> first;
    for (const std::string& w : command_writers_) {
      const std::optional<std::string> why = why_gone(w);
      if (!why) return std::nullopt;
      if (!first) first = Gone{w, *why};
    }
    return first;
  }
  if (const std::optional<std::string> why = why_gone(awaited)) return Gone{awaited, *why};
  for (const std::string& r : relays_) {
    if (const std::optional<std::string> why = why_gone(r)) return Gone{r, *why};
  }
  return std::nullopt;
}

bool CommandSourceWatch::another_writer_lives(const std::string& gone_node) {
  return std::any_of(command_writers_.begin(), command_writers_.end(),
                     [&](const std::string& w) { return w != gone_node && !why_gone(w); });
}

bool CommandSourceWatch::rejoins_after(const std::vector<StepPause>& pauses, std::uint64_t step,
                                       const std::string& node) {
  return std::any_of(pauses.begin(), pauses.end(), [&](const StepPause& p) {
    return p.step > step && std::find(p.rejoin.begin(), p.rejoin.end(), node) != p.rejoin.end();
  });
}

std::string CommandSourceWatch::describe(const std::string& node) {
  const std::optional<node::Peer> p = directory_.find(node, run_id_);
  if (!p) return "'" + node + "' (not announced)";
  return "'" + node + "' (" + (p->alive ? node::state_name(p->state) : "gone") + ")";
}

}  // namespace ntvarm::plant
