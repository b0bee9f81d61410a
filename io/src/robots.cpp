#include "ntvarm/io/robots.hpp"

#include <stdexcept>

#include "ntvarm/io/urdf.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {

namespace {

// Robots shipped as URDF files in robots/ (name -> file name).
const std::vector<std::pair<std::string, std::string>>& shipped_robots() {
  static const std::vector<std::pair<std::string, std::string>> robots = {{"panda", "panda.urdf"}};
  return robots;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string known_names() {
  std::string known;
  for (const auto& n : robot_names()) known += (known.empty() ? "" : ", ") + n;
  return known;
}

}  // namespace

std::vector<std::string> robot_names() {
  std::vector<std::string> names = builtin_robot_names();
  for (const auto& robot : shipped_robots()) names.push_back(robot.first);
  return names;
}

std::string shipped_robot_path(const std::string& name) {
  for (const auto& [robot, file] : shipped_robots()) {
    if (robot == name) return std::string(NTVARM_ROBOTS_DIR) + "/" + file;
  }
  throw std::invalid_argument(
      "'" + name + "' is not a robot shipped as a URDF file (known robots: " + known_names() + ")");
}

Model load_robot(const std::string& name_or_path) {
  if (ends_with(name_or_path, ".urdf")) return load_urdf(name_or_path);
  for (const auto& robot : shipped_robots()) {
    if (robot.first == name_or_path) return load_urdf(shipped_robot_path(name_or_path));
  }
  for (const auto& builtin : builtin_robot_names()) {
    if (builtin == name_or_path) {
      Model model = builtin_robot(name_or_path);
      validate(model, "built-in");
      return model;
    }
  }
  throw std::invalid_argument("unknown robot '" + name_or_path + "' (known robots: " + known_names() +
                              ", or a path ending in .urdf)");
}

}  // namespace ntvarm
