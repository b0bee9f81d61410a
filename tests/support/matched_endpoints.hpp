// Matched-endpoint counts for tests of the transport itself and for test fixtures on a private domain where
// the one peer is known. Nodes and tools never wait for a count, which any observer satisfies: they wait for
// the peer they mean by its announced name (docs/identity.md), so the transport offers no such wait.
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>

#include "ntvarm/transport/reader.hpp"
#include "ntvarm/transport/writer.hpp"

namespace ntvarm::testing {

/// Polls until `writer` has matched at least `count` readers; false on timeout.
inline bool wait_for_matched_readers(const transport::WriterBase& writer, std::int32_t count,
                                     std::chrono::nanoseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (writer.matched_readers() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// Polls until `reader` has matched at least `count` writers; false on timeout.
inline bool wait_for_matched_writers(const transport::ReaderBase& reader, std::int32_t count,
                                     std::chrono::nanoseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (reader.matched_writers() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace ntvarm::testing
