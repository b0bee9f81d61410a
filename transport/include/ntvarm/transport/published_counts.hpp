// How many samples a node published on each topic, for its summary. On a reliable keep-all topic a reader
// that kept up (the recorder) must have received exactly this many from the node's writer; the launcher
// compares the two after a run (summary.json "delivery").
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "ntvarm/transport/writer.hpp"

namespace ntvarm::transport {

class PublishedCounts {
 public:
  /// Adds what `writer` has written so far to its topic's count (several writers may share a topic).
  PublishedCounts& add(const WriterBase& writer);
  const std::map<std::string, std::uint64_t>& by_topic() const noexcept { return by_topic_; }
  /// {"topic": count, ...}
  std::string to_json() const;

 private:
  std::map<std::string, std::uint64_t> by_topic_;
};

}  // namespace ntvarm::transport
