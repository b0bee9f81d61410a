// Which node wrote a sample: the node name announced by the participant of the sample's writer (discovery's
// DCPSPublication and DCPSParticipant), so a node can take loop samples only from the peers its
// configuration names. Without DDS Security the name is what the remote process chose to announce: it tells
// the loop's own nodes apart from an observer, a stray node or a test participant, it does not authenticate.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/participant_monitor.hpp"
#include "ntvarm/transport/publication_monitor.hpp"
#include "ntvarm/transport/writer.hpp"

namespace ntvarm::node {

class WriterNames {
 public:
  explicit WriterNames(const transport::Participant& participant);

  /// The node name announced by the participant of this writer; empty when it announced none or is unknown.
  /// A writer's discovery precedes its first sample, so an unknown handle is looked up again at once.
  const std::string& node_of(std::uint64_t publication_handle);
  /// The node name a participant announced (empty: unknown or none).
  const std::string& participant_name(const std::array<std::uint8_t, 16>& guid);
  /// The participant of this writer (empty: not discovered yet).
  std::optional<std::array<std::uint8_t, 16>> participant_of(std::uint64_t publication_handle);

 private:
  void refresh();

  transport::PublicationMonitor publications_;
  transport::ParticipantMonitor participants_;
  std::map<std::uint64_t, std::array<std::uint8_t, 16>> writer_participant_;
  std::map<std::array<std::uint8_t, 16>, std::string> participant_name_;
  std::string none_;
};

/// Accepts samples only from writers whose node is one of `allowed` (empty: from any writer). The verdict of
/// a writer is kept once its node is known.
class WriterFilter {
 public:
  WriterFilter(const transport::Participant& participant, std::vector<std::string> allowed);

  bool accepts(std::uint64_t publication_handle);
  bool filtering() const { return !allowed_.empty(); }
  /// Writers refused so far (each once), as "node (writer handle)" or "an unnamed participant (...)".
  const std::vector<std::string>& refused_writers() const { return refused_; }

 private:
  WriterNames names_;
  std::set<std::string> allowed_;
  std::map<std::uint64_t, bool> verdict_;
  std::set<std::uint64_t> reported_;
  std::vector<std::string> refused_;
};

/// Of `nodes`, those that have no reader matched by `writer` yet (empty: every one is reached).
std::vector<std::string> unreached_nodes(const transport::WriterBase& writer, WriterNames& names,
                                         const std::vector<std::string>& nodes);

/// "a,b,c" -> {"a", "b", "c"} (empty items dropped).
std::vector<std::string> split_names(const std::string& list);

}  // namespace ntvarm::node
