#pragma once

#include <cstdint>

namespace ntvarm::transport {

// What DDS tells about a received sample.
struct SampleInfo {
  bool valid_data = false;      // false: only the key is set (the instance was disposed / has no writers)
  bool instance_alive = false;  // the instance has live writers and was not disposed
  std::int64_t source_timestamp_ns = 0;  // writer's clock when written
  std::uint64_t publication_handle = 0;  // identifies the writer
  std::uint64_t instance_handle = 0;     // identifies the key value
};

}  // namespace ntvarm::transport
