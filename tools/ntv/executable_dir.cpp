#include <filesystem>
#include <system_error>

#include "verbs.hpp"

namespace ntvarm::cli {

std::string executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("build/bin") : exe.parent_path().string();
}

}  // namespace ntvarm::cli
