#include "request_client.hpp"

#include <time.h>

namespace ntvarm::cli {

std::uint64_t fresh_request_id() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace ntvarm::cli
