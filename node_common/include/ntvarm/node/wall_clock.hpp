// Wall-clock time stamps carried in messages (source_wall_time_ns fields): CLOCK_REALTIME, so stamps from
// different processes and hosts compare.
#pragma once

#include <time.h>

#include <cstdint>

namespace ntvarm {

inline std::int64_t wall_time_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace ntvarm
