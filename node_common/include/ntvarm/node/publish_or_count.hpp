// Writing for a node that must outlive its readers. A reliable write blocks for its max_blocking_time while
// a reader's history stays full (a recorder that fell behind, a reader that died and is not yet dropped by
// discovery) and then fails; a node that threw there would stop its loop for a reader's sake. So the node
// counts the failure and goes on; the plant's gate and safe hold cover a command that did not go out.
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <string>

namespace ntvarm {

/// Writes `sample` with `writer.try_write` (a transport::Writer); on failure adds one to `failures` and logs
/// the first failure and every 100th after it. Returns whether the sample went out.
template <class Writer, class Sample>
bool publish_or_count(const Writer& writer, const Sample& sample, const std::string& node,
                      std::uint64_t& failures) {
  if (writer.try_write(sample)) return true;
  if (++failures % 100 == 1) {
    spdlog::warn("{}: writing on '{}' failed ({}; {} failed writes so far)", node, writer.topic_name(),
                 writer.last_failure(), failures);
  }
  return false;
}

}  // namespace ntvarm
