// Rogue command writers (with a selected source; see PlantOptions::command_relays). A writer of the plant's
// command topic is legitimate when its participant announces itself as the selected source or as one of the
// relays; the commands of any other writer are dropped and counted, and each such writer is logged once. A
// legitimate writer that sends commands of another source is counted too (the gate then rejects them as
// wrong_source). Announcements are not authenticated: only DDS Security stops a rogue that lies about its
// name.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/participant_monitor.hpp"
#include "ntvarm/transport/publication_monitor.hpp"

namespace ntvarm::plant {

class RogueWriterMonitor {
 public:
  /// `selected_source` empty: no writer is expected in particular and the monitor accepts everything.
  RogueWriterMonitor(const transport::Participant& participant, std::string command_topic,
                     std::string selected_source, std::vector<std::string> relays, std::string node_name);

  /// Takes what discovery learnt since the last call and classifies the command topic's writers. `final`:
  /// the run is over; a writer whose participant never announced itself counts as rogue.
  void watch(bool final = false);
  /// Before the gate, for each command taken: false drops it (a rogue writer's).
  bool accept(std::uint64_t publication_handle, std::string_view source);

  std::uint64_t rogue_writers() const { return rogue_writers_; }
  std::uint64_t rogue_commands() const { return rogue_commands_; }

 private:
  using Guid = std::array<std::uint8_t, 16>;
  // A writer of the command topic, as discovery and its commands show it.
  struct CommandWriter {
    std::uint64_t handle = 0;  // publication handle (SampleInfo::publication_handle of its samples)
    Guid participant{};
    bool discovered = false;  // seen on DCPSPublication (else only its samples were)
    bool rogue = false;       // not from an expected node: its commands are dropped
    bool reported = false;    // logged (once per writer) and counted in rogue_writers_
    std::uint64_t rogue_commands = 0;
  };

  bool active() const { return !source_.empty(); }
  bool expected_node(const Guid& participant) const;
  std::string writer_name(const CommandWriter& w) const;
  void report(CommandWriter& w, const std::string& why);
  CommandWriter& writer(std::uint64_t handle);

  transport::PublicationMonitor publications_;
  transport::ParticipantMonitor participants_;
  std::string command_topic_, source_;
  std::vector<std::string> relays_;
  std::string node_name_;
  std::map<Guid, std::string> participant_names_;  // alive participants' announced names
  std::vector<CommandWriter> writers_;
  std::uint64_t rogue_writers_ = 0, rogue_commands_ = 0;
};

}  // namespace ntvarm::plant
