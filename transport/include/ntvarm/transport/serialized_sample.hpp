#pragma once

#include <cstddef>
#include <vector>

#include "ntvarm/transport/sample_info.hpp"

namespace ntvarm::transport {

// A sample as bytes on the wire: CDR with its 4-byte encapsulation header (what MCAP stores with message
// encoding "cdr").
struct SerializedSample {
  std::vector<std::byte> cdr;
  SampleInfo info;
};

}  // namespace ntvarm::transport
