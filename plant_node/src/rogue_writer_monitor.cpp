#include "ntvarm/plant/rogue_writer_monitor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>

namespace ntvarm::plant {

RogueWriterMonitor::RogueWriterMonitor(const transport::Participant& participant, std::string command_topic,
                                       std::string selected_source, std::vector<std::string> relays,
                                       std::string node_name)
    : publications_(participant),
      participants_(participant),
      command_topic_(std::move(command_topic)),
      source_(std::move(selected_source)),
      relays_(std::move(relays)),
      node_name_(std::move(node_name)) {}

std::string RogueWriterMonitor::writer_name(const CommandWriter& w) const {
  const auto it = participant_names_.find(w.participant);
  std::string name = it == participant_names_.end() || it->second.empty()
                         ? "an unnamed participant"
                         : "participant '" + it->second + "'";
  char guid[40];
  std::snprintf(guid, sizeof guid, "%02x%02x%02x%02x:%02x%02x%02x%02x:%02x%02x%02x%02x", w.participant[0],
                w.participant[1], w.participant[2], w.participant[3], w.participant[4], w.participant[5],
                w.participant[6], w.participant[7], w.participant[8], w.participant[9], w.participant[10],
                w.participant[11]);
  return name + " (" + guid + ", writer " + std::to_string(w.handle) + ")";
}

bool RogueWriterMonitor::expected_node(const Guid& participant) const {
  const auto it = participant_names_.find(participant);
  if (it == participant_names_.end() || it->second.empty()) return false;
  const std::string& name = it->second;
  return name == source_ || std::find(relays_.begin(), relays_.end(), name) != relays_.end();
}

void RogueWriterMonitor::report(CommandWriter& w, const std::string& why) {
  if (w.reported) return;
  w.reported = true;
  ++rogue_writers_;
  spdlog::warn("{}: rogue command writer: {} {} (selected source '{}'; {} rogue writer(s) so far)",
               node_name_, writer_name(w), why, source_, rogue_writers_);
}

void RogueWriterMonitor::watch(bool final) {
  if (!active()) return;
  for (const transport::DiscoveredParticipant& p : participants_.take()) {
    if (p.alive && !p.node_name.empty()) participant_names_[p.guid] = p.node_name;
  }
  for (const transport::DiscoveredPublication& p : publications_.take()) {
    if (!p.alive || p.local || p.topic_name != command_topic_) continue;
    CommandWriter& w = writer(p.publication_handle);
    w.participant = p.participant_guid;
    w.discovered = true;
  }
  for (CommandWriter& w : writers_) {
    if (!w.discovered) continue;
    const bool named = participant_names_.count(w.participant) != 0;
    if (expected_node(w.participant)) continue;
    if (named || final) {
      w.rogue = true;
      report(w, "writes the command topic " + command_topic_ + " but is not an expected node");
    }
  }
}

RogueWriterMonitor::CommandWriter& RogueWriterMonitor::writer(std::uint64_t handle) {
  for (CommandWriter& w : writers_) {
    if (w.handle == handle) return w;
  }
  writers_.push_back({});
  writers_.back().handle = handle;
  return writers_.back();
}

bool RogueWriterMonitor::accept(std::uint64_t handle, std::string_view source) {
  if (!active()) return true;
  CommandWriter* w = nullptr;
  for (CommandWriter& c : writers_) {
    if (c.handle == handle) w = &c;
  }
  if (w == nullptr || (!w->rogue && !expected_node(w->participant))) {
    // A writer we have a sample of is matched, so discovery knows it: take what it knows now.
    watch();
    w = &writer(handle);
    if (!w->rogue && !expected_node(w->participant)) {
      w->rogue = true;
      report(*w, "sends commands but is not an expected node");
    }
  }
  if (w->rogue) {
    ++w->rogue_commands;
    ++rogue_commands_;
    return false;
  }
  if (source != source_) {
    ++w->rogue_commands;
    ++rogue_commands_;
    report(*w, "sends commands of source '" + std::string(source) + "'");
  }
  return true;
}

}  // namespace ntvarm::plant
