// A node that the launcher restarts (`--restart N`) reads the same configuration file as its first start and
// writes its outputs beside the first ones: "commands.csv" becomes "commands.restartN.csv".
#pragma once

#include <filesystem>
#include <string>

namespace ntvarm {

inline std::string restart_output_path(const std::string& path, unsigned restart) {
  if (path.empty() || restart == 0) return path;
  const std::filesystem::path p(path);
  return (p.parent_path() /
          (p.stem().string() + ".restart" + std::to_string(restart) + p.extension().string()))
      .string();
}

}  // namespace ntvarm
