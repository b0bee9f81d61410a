#include "ntvarm/node/peer_matches.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>
#include <thread>

namespace ntvarm::node {

void PeerMatches::need(const transport::WriterBase& writer, const std::vector<std::string>& nodes) {
  if (nodes.empty()) return;
  needs_.push_back({[&writer] { return writer.matched_reader_participants(); },
                    "reader of '" + writer.topic_name() + "'", nodes});
}

void PeerMatches::need(const transport::ReaderBase& reader, const std::vector<std::string>& nodes) {
  if (nodes.empty()) return;
  needs_.push_back({[&reader] { return reader.matched_writer_participants(); },
                    "writer of '" + reader.topic_name() + "'", nodes});
}

std::vector<std::string> PeerMatches::missing() {
  std::vector<std::string> out;
  for (const Need& n : needs_) {
    std::set<std::string> matched;
    for (const auto& guid : n.matched()) matched.insert(names_.participant_name(guid));
    for (const std::string& node : n.nodes) {
      if (matched.count(node) == 0) out.push_back("'" + node + "' (" + n.endpoint + ")");
    }
  }
  return out;
}

std::vector<std::string> PeerMatches::wait(const std::string& who, std::chrono::nanoseconds timeout,
                                           const std::function<bool()>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  auto next_note = started + std::chrono::seconds(2);
  for (;;) {
    std::vector<std::string> left = missing();
    const auto now = Clock::now();
    if (left.empty() || stop() || (timeout.count() >= 0 && now - started >= timeout)) return left;
    if (now >= next_note) {
      spdlog::info("{}: waiting for {} ({} more)", who, left.front(), left.size() - 1);
      next_note = now + std::chrono::seconds(2);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::vector<std::string> without(const std::vector<std::string>& names,
                                 const std::vector<std::string>& except) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (std::find(except.begin(), except.end(), n) == except.end()) out.push_back(n);
  }
  return out;
}

std::vector<std::string> among(const std::vector<std::string>& names,
                               const std::vector<std::string>& others) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (std::find(others.begin(), others.end(), n) != others.end()) out.push_back(n);
  }
  return out;
}

}  // namespace ntvarm::node
