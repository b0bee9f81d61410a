// ntv robot info ROBOT [--lock J=V,..] [--chain BASE,TIP] [--strict] [--json]
// Prints a robot's tree as ntvarm loaded it: joints in model order with their parent, type, limits and the
// mass each moves, the file's links welded into each body, and what was ignored or warned about on loading.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {

namespace {

struct RobotInfoOptions {
  std::string robot;
  RobotReductionOptions reduction;
  bool json = false;
};

std::string type_of(const Link& link) {
  if (link.joint_type == JointType::Prismatic) return "prismatic";
  return std::isinf(link.limits.lower) && std::isinf(link.limits.upper) ? "continuous" : "revolute";
}

// A limit, or null (JSON) / "-" (text) where the file states none.
nlohmann::json limit(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
std::string text(double v) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  os << v;
  return os.str();
}

int run_robot_info(const RobotInfoOptions& o) {
  const LoadedRobot robot = load_robot_spec(o.robot, o.reduction.reduction());
  const Model& model = robot.model;
  const auto parent_name = [&](std::size_t i) {
    const int p = model.parent(i);
    return p < 0 ? robot.root : model.links[static_cast<std::size_t>(p)].name;
  };
  // Which links of the file each body of the (reduced) model carries.
  const auto welded = [&](const std::string& link) {
    std::vector<std::string> names;
    for (std::size_t j = 0; j < robot.full.dof(); ++j) {
      if (robot.full.links[j].name != link) continue;
      for (const UrdfFrame& f : robot.frames) {
        if (f.model_link == static_cast<int>(j) && f.name != link) names.push_back(f.name);
      }
    }
    return names;
  };
  if (o.json) {
    nlohmann::json joints = nlohmann::json::array();
    for (std::size_t i = 0; i < model.dof(); ++i) {
      const Link& l = model.links[i];
      joints.push_back({{"name", l.joint_name},
                        {"type", type_of(l)},
                        {"link", l.name},
                        {"parent", parent_name(i)},
                        {"mass", l.inertia.mass},
                        {"welded", welded(l.name)},
                        {"lower", limit(l.limits.lower)},
                        {"upper", limit(l.limits.upper)},
                        {"velocity", limit(l.limits.velocity)},
                        {"effort", limit(l.limits.effort)}});
    }
    const nlohmann::json out = {{"robot", model.name},         {"root", robot.root},
                                {"dof", model.dof()},          {"joints", joints},
                                {"notes", robot.notes},        {"warnings", robot.warnings},
                                {"full_dof", robot.full.dof()}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::ostringstream os;
  os << "robot " << model.name << ": " << model.dof() << " joints";
  if (robot.full.dof() != model.dof()) os << " (of " << robot.full.dof() << " in the file)";
  os << ", fixed base '" << robot.root << "'\n";
  os << "  #  joint                 type        link                  parent                mass kg  lower  "
        "upper  "
        "velocity  effort\n";
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Link& l = model.links[i];
    char line[256];
    std::snprintf(line, sizeof line, "%3zu  %-20s  %-10s  %-20s  %-20s  %7.4g  %5s  %5s  %8s  %6s\n", i,
                  l.joint_name.c_str(), type_of(l).c_str(), l.name.c_str(), parent_name(i).c_str(),
                  l.inertia.mass, text(l.limits.lower).c_str(), text(l.limits.upper).c_str(),
                  text(l.limits.velocity).c_str(), text(l.limits.effort).c_str());
    os << line;
    const auto w = welded(l.name);
    if (!w.empty()) {
      os << "     welded into " << l.name << ":";
      for (const auto& n : w) os << " " << n;
      os << "\n";
    }
  }
  for (const std::string& n : robot.notes) os << "note: " << n << "\n";
  for (const std::string& w : robot.warnings) os << "warning: " << w << "\n";
  std::fputs(os.str().c_str(), stdout);
  return 0;
}

}  // namespace

Run add_robot_verb(CLI::App& app) {
  auto options = std::make_shared<RobotInfoOptions>();
  CLI::App* sub = app.add_subcommand("robot", "Inspect a robot description");
  sub->require_subcommand(1);
  CLI::App* info =
      sub->add_subcommand("info", "The tree as loaded: joints, links, limits, masses, notes, warnings");
  info->add_option("robot", options->robot, "built-in robot name, URDF path or robot specification")
      ->required();
  add_robot_reduction_options(*info, options->reduction);
  info->add_flag("--json", options->json, "print one JSON object");
  return [options] { return run_robot_info(*options); };
}

}  // namespace ntvarm::cli
