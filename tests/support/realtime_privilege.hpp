// Whether this machine grants SCHED_FIFO to a test's child processes: a test whose subject is the real-time
// placement skips (GTEST_SKIP, reported by CTest) where it is refused instead of accepting the time-shared
// outcome as a pass.
#pragma once

#include <cstdlib>
#include <string>

namespace ntvarm::testing {

// Empty when `chrt -f` may start a process at SCHED_FIFO priority `priority`; else why not.
inline std::string fifo_refused(int priority = 1) {
  const std::string cmd = "chrt -f " + std::to_string(priority) + " true > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0
             ? std::string()
             : "SCHED_FIFO priority " + std::to_string(priority) + " is refused here (chrt -f failed)";
}

}  // namespace ntvarm::testing
