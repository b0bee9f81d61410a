// What a relay did to its traffic, counted per relay (every robot and copy together). The same counts are
// published in WireStatus and written to the node's summary.
#pragma once

#include <cstdint>

namespace ntvarm::wire {

struct RelayCounters {
  std::uint64_t received = 0;    // input samples with data
  std::uint64_t forwarded = 0;   // output samples written (copies, held and initial ones included)
  std::uint64_t dropped = 0;     // inputs lost (random or burst loss)
  std::uint64_t duplicated = 0;  // extra copies written
  std::uint64_t reordered = 0;   // outputs older than an output written before them
  std::uint64_t delayed = 0;     // outputs that went through a delay (lockstep: content older than its stamp)
  std::uint64_t noised = 0;      // inputs with noise added
  std::uint64_t rate_limited = 0;  // inputs refused by the rate limit
  std::uint64_t held = 0;          // lockstep: outputs repeating the last content (stale) or the initial one
  std::uint64_t superseded = 0;    // lockstep: inputs that arrived with a newer one and were never delivered
  std::uint64_t ignored =
      0;  // inputs not handled: lockstep repeats of a step, or before the plant side opened
  std::uint64_t pending = 0;  // realtime: samples still waiting for their due time (at exit)
};

}  // namespace ntvarm::wire
