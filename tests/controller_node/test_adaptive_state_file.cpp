// The saved adaptive state file (--load-state, the launcher's initial_controller_state): one finite number a
// line, or an error naming the file and line. Trailing characters after a number are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ntvarm/controller/adaptive_state_file.hpp"

namespace ntvarm::controller {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("ntvarm_state_" + std::to_string(getpid()) + "_" + name))
          .string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    read_adaptive_state(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AdaptiveStateFile, ReadsOneNumberALine) {
  const std::string path = write_file("good", "1.5\n-2e-3\r\n\n 4 \n");
  const Eigen::VectorXd v = read_adaptive_state(path);
  ASSERT_EQ(v.size(), 3);
  EXPECT_EQ(v(0), 1.5);
  EXPECT_EQ(v(1), -2e-3);
  EXPECT_EQ(v(2), 4.0);
  std::filesystem::remove(path);
}

TEST(AdaptiveStateFile, RefusesTrailingCharactersAndNonFiniteValuesWithFileAndLine) {
  for (const std::string bad : {"1.5abc", "1.5 2", "inf", "nan", "0x10", "1e999", "abc"}) {
    const std::string path = write_file("bad", "0.5\n" + bad + "\n");
    EXPECT_EQ(error_of(path).rfind(path + ":2: not a saved adaptive state", 0), 0u)
        << bad << ": " << error_of(path);
    std::filesystem::remove(path);
  }
  EXPECT_EQ(error_of("/nonexistent/state.txt"), "cannot read /nonexistent/state.txt");
}

}  // namespace
}  // namespace ntvarm::controller
