#include "ntvarm/transport/error.hpp"

#include <dds/dds.h>

namespace ntvarm::transport {

DdsError::DdsError(std::string_view operation, std::int32_t return_code)
    : std::runtime_error("DDS " + std::string(operation) + " failed: " + dds_strretcode(return_code)),
      return_code_(return_code) {}

std::int32_t check_return(std::int32_t rc, std::string_view operation) {
  if (rc < 0) throw DdsError(operation, rc);
  return rc;
}

}  // namespace ntvarm::transport
