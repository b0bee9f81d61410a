// Whether this node's endpoints are matched, on its own side, with those of the peers it needs. Discovery is
// seen by each side on its own: a reader that sees our writer does not mean our writer sees that reader, and
// only a writer that has matched a reader keeps its samples for it (Cyclone then repeats them to a reader
// that matched it later). So a node checks its own writers (the named nodes' readers are matched) and its
// own readers (the named nodes' writers are matched), by the node names their participants announce: any
// observer, a recorder say, would satisfy a count.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/reader.hpp"
#include "ntvarm/transport/writer.hpp"

namespace ntvarm::node {

class PeerMatches {
 public:
  explicit PeerMatches(const transport::Participant& participant) : names_(participant) {}

  /// `writer` must have matched a reader of each of `nodes` (the endpoint outlives this object).
  void need(const transport::WriterBase& writer, const std::vector<std::string>& nodes);
  /// `reader` must have matched a writer of each of `nodes`.
  void need(const transport::ReaderBase& reader, const std::vector<std::string>& nodes);

  /// "'node' (reader of 'topic')" for each match still missing; empty when every one is there.
  std::vector<std::string> missing();
  bool empty() const { return needs_.empty(); }

  /// Polls until nothing is missing, `stop()` holds or the timeout ends (a negative timeout: no end); says
  /// what it waits for every 2 s (as `who`). Returns what is still missing.
  std::vector<std::string> wait(const std::string& who, std::chrono::nanoseconds timeout,
                                const std::function<bool()>& stop);

 private:
  struct Need {
    std::function<std::vector<std::array<std::uint8_t, 16>>()> matched;
    std::string endpoint;  // "reader of 'topic'" / "writer of 'topic'": what the peer must have
    std::vector<std::string> nodes;
  };
  WriterNames names_;
  std::vector<Need> needs_;
};

/// `names` without those in `except` (keeps the order).
std::vector<std::string> without(const std::vector<std::string>& names,
                                 const std::vector<std::string>& except);

/// `names` that are also in `others` (keeps the order).
std::vector<std::string> among(const std::vector<std::string>& names, const std::vector<std::string>& others);

}  // namespace ntvarm::node
