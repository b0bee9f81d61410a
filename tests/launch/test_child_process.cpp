// launch::ChildProcess: what a child starts with besides its command line.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "ntvarm/launch/child_process.hpp"

namespace ntvarm::launch {
namespace {

// Everything the child printed, once it ended.
std::string output_of(ChildProcess& c) {
  std::string text;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < give_up) {
    for (const std::string& line : c.read_lines()) text += line + "\n";
    if (c.output_fd() < 0 && c.poll_exit()) return text;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return text + "(still running)";
}

int own_nice() {
  errno = 0;
  const int n = ::getpriority(PRIO_PROCESS, 0);
  return errno == 0 ? n : -100;
}

// `nice` levels are added to the launcher's own (coreutils' nice with no argument prints the value it runs
// at), capped at 19 as the kernel does; none leaves the child at the launcher's.
TEST(ChildProcess, StartsTheGivenNiceLevelsBelowItsParent) {
  const int own = own_nice();
  ASSERT_NE(own, -100);
  ChildProcess plain("/usr/bin/nice", {});
  EXPECT_EQ(output_of(plain), std::to_string(own) + "\n");
  ChildProcess lower("/usr/bin/nice", {}, {}, {}, 7);
  EXPECT_EQ(output_of(lower), std::to_string(std::min(own + 7, 19)) + "\n");
  ASSERT_TRUE(lower.poll_exit().has_value());
  EXPECT_TRUE(lower.poll_exit()->success());
}

TEST(ChildProcess, RefusesANiceIncrementOutsideZeroToNineteen) {
  EXPECT_THROW(ChildProcess("/usr/bin/nice", {}, {}, {}, -1), std::invalid_argument);
  EXPECT_THROW(ChildProcess("/usr/bin/nice", {}, {}, {}, 20), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::launch
