// What a call's std::invalid_argument says, for tests of error messages: "" when it throws none.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace ntvarm::testing {

inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace ntvarm::testing
