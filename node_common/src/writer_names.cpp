#include "ntvarm/node/writer_names.hpp"

#include <set>
#include <sstream>

namespace ntvarm::node {

WriterNames::WriterNames(const transport::Participant& participant)
    : publications_(participant), participants_(participant) {}

void WriterNames::refresh() {
  for (const transport::DiscoveredParticipant& p : participants_.take()) {
    if (p.alive && !p.node_name.empty()) participant_name_[p.guid] = p.node_name;
  }
  for (const transport::DiscoveredPublication& p : publications_.take()) {
    if (p.alive) writer_participant_[p.publication_handle] = p.participant_guid;
  }
}

const std::string& WriterNames::node_of(std::uint64_t publication_handle) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const auto w = writer_participant_.find(publication_handle);
    if (w != writer_participant_.end()) {
      const auto p = participant_name_.find(w->second);
      if (p != participant_name_.end()) return p->second;
    }
    if (attempt == 0) refresh();
  }
  return none_;
}

const std::string& WriterNames::participant_name(const std::array<std::uint8_t, 16>& guid) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const auto p = participant_name_.find(guid);
    if (p != participant_name_.end()) return p->second;
    if (attempt == 0) refresh();
  }
  return none_;
}

std::optional<std::array<std::uint8_t, 16>> WriterNames::participant_of(std::uint64_t publication_handle) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const auto w = writer_participant_.find(publication_handle);
    if (w != writer_participant_.end()) return w->second;
    if (attempt == 0) refresh();
  }
  return std::nullopt;
}

std::vector<std::string> unreached_nodes(const transport::WriterBase& writer, WriterNames& names,
                                         const std::vector<std::string>& nodes) {
  std::set<std::string> reached;
  for (const auto& guid : writer.matched_reader_participants()) reached.insert(names.participant_name(guid));
  std::vector<std::string> out;
  for (const std::string& n : nodes) {
    if (reached.count(n) == 0) out.push_back(n);
  }
  return out;
}

WriterFilter::WriterFilter(const transport::Participant& participant, std::vector<std::string> allowed)
    : names_(participant), allowed_(allowed.begin(), allowed.end()) {}

bool WriterFilter::accepts(std::uint64_t publication_handle) {
  if (allowed_.empty()) return true;
  if (const auto it = verdict_.find(publication_handle); it != verdict_.end()) return it->second;
  const std::string& node = names_.node_of(publication_handle);
  const bool ok = allowed_.count(node) != 0;
  // An unknown writer is refused now and asked about again next time (its announcement may still come).
  if (!node.empty()) verdict_[publication_handle] = ok;
  if (!ok && reported_.insert(publication_handle).second) {
    std::ostringstream who;
    who << (node.empty() ? std::string("an unnamed participant") : "'" + node + "'") << " (writer "
        << publication_handle << ")";
    refused_.push_back(who.str());
  }
  return ok;
}

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace ntvarm::node
