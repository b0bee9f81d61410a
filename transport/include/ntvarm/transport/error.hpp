#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ntvarm::transport {

// A Cyclone DDS call failed; what() names the operation and carries dds_strretcode's text.
class DdsError : public std::runtime_error {
 public:
  DdsError(std::string_view operation, std::int32_t return_code);
  std::int32_t return_code() const noexcept { return return_code_; }

 private:
  std::int32_t return_code_;
};

// Returns rc when it is not a DDS error code, else throws DdsError(operation, rc).
std::int32_t check_return(std::int32_t rc, std::string_view operation);

}  // namespace ntvarm::transport
