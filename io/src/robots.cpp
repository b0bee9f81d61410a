#include "ntvarm/io/robots.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ntvarm/io/urdf.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/model/reduced_model.hpp"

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

bool is_yaml_spec(const std::string& spec) {
  const auto first = spec.find_first_not_of(" \t\r\n");
  return (first != std::string::npos && spec[first] == '{') || ends_with(spec, ".yaml") ||
         ends_with(spec, ".yml");
}

struct Spec {
  std::string file;
  RobotReduction reduction;
};

[[noreturn]] void spec_fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("robot specification " + where + ": " + what);
}

Spec parse_spec(const std::string& text) {
  const bool from_file = !text.empty() && text.find_first_not_of(" \t\r\n") != std::string::npos &&
                         text[text.find_first_not_of(" \t\r\n")] != '{';
  const std::string where = from_file ? text : "'" + text + "'";
  YAML::Node root;
  std::filesystem::path folder;
  try {
    if (from_file) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(text, ec)) spec_fail(where, "file not found");
      root = YAML::LoadFile(text);
      folder = std::filesystem::path(text).parent_path();
    } else {
      root = YAML::Load(text);
    }
  } catch (const YAML::Exception& e) {
    spec_fail(where, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) spec_fail(where, "expected a mapping with file: (and lock:, chain:, strict:)");
  Spec spec;
  try {
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      const YAML::Node& value = entry.second;
      if (key == "file") {
        spec.file = value.as<std::string>();
        if (ends_with(spec.file, ".urdf") && std::filesystem::path(spec.file).is_relative() &&
            !folder.empty()) {
          spec.file = (folder / spec.file).lexically_normal().string();
        }
      } else if (key == "lock") {
        if (!value.IsMap()) spec_fail(where, "lock: expected a mapping of joint name to position");
        for (const auto& joint : value) {
          const double q = joint.second.as<double>();
          if (!std::isfinite(q)) spec_fail(where, "lock: " + joint.first.as<std::string>() + ": not finite");
          spec.reduction.lock.emplace_back(joint.first.as<std::string>(), q);
        }
      } else if (key == "chain") {
        if (!value.IsMap() || !value["base"] || !value["tip"]) {
          spec_fail(where, "chain: expected {base: LINK, tip: LINK}");
        }
        for (const auto& k : value) {
          const std::string name = k.first.as<std::string>();
          if (name != "base" && name != "tip")
            spec_fail(where, "chain: unknown key '" + name + "' (base, tip)");
        }
        spec.reduction.chain_base = value["base"].as<std::string>();
        spec.reduction.chain_tip = value["tip"].as<std::string>();
      } else if (key == "strict") {
        spec.reduction.strict = value.as<bool>();
      } else {
        spec_fail(where, "unknown key '" + key + "' (file, lock, chain, strict)");
      }
    }
  } catch (const YAML::Exception& e) {
    spec_fail(where, std::string("bad value: ") + e.what());
  }
  if (spec.file.empty()) spec_fail(where, "file: missing");
  if (is_yaml_spec(spec.file)) spec_fail(where, "file: must name a robot or a .urdf file");
  return spec;
}

// The full tree and the frame of every link name a chain may name.
UrdfRobot load_plain(const std::string& name_or_path, bool strict) {
  UrdfOptions options;
  options.strict = strict;
  if (ends_with(name_or_path, ".urdf")) return read_urdf(name_or_path, options);
  for (const auto& robot : shipped_robots()) {
    if (robot.first == name_or_path) return read_urdf(shipped_robot_path(name_or_path), options);
  }
  for (const auto& builtin : builtin_robot_names()) {
    if (builtin == name_or_path) {
      UrdfRobot robot;
      robot.model = builtin_robot(name_or_path);
      validate(robot.model, "built-in");
      robot.root = "base";
      robot.frames.push_back({"base", kBaseParent, Placement::identity()});
      for (std::size_t i = 0; i < robot.model.dof(); ++i) {
        robot.frames.push_back({robot.model.links[i].name, static_cast<int>(i), Placement::identity()});
      }
      return robot;
    }
  }
  throw std::invalid_argument("unknown robot '" + name_or_path + "' (known robots: " + known_names() +
                              ", a path ending in .urdf, or a robot specification)");
}

std::string joint_names(const Model& model) {
  std::string names;
  for (const Link& l : model.links) names += (names.empty() ? "" : ", ") + l.joint_name;
  return names;
}

std::size_t joint_index(const Model& model, const std::string& name, const std::string& where) {
  for (std::size_t i = 0; i < model.dof(); ++i) {
    if (model.links[i].joint_name == name) return i;
  }
  throw std::invalid_argument(where + ": no joint '" + name + "' in '" + model.name +
                              "' (joints: " + joint_names(model) + ")");
}

int link_of(const UrdfRobot& robot, const std::string& name, const std::string& where) {
  for (const UrdfFrame& f : robot.frames) {
    if (f.name == name) return f.model_link;
  }
  std::string names;
  for (const UrdfFrame& f : robot.frames) names += (names.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument(where + ": no link '" + name + "' in '" + robot.model.name +
                              "' (links: " + names + ")");
}

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

LoadedRobot reduce(UrdfRobot robot, const RobotReduction& r, const std::string& source) {
  LoadedRobot out;
  out.full = robot.model;
  out.root = robot.root;
  out.frames = robot.frames;
  out.notes = robot.notes;
  out.warnings = robot.warnings;
  const Model& full = robot.model;
  std::vector<std::pair<std::size_t, double>> locked;
  std::set<std::size_t> named;
  for (const auto& [name, q] : r.lock) {
    const std::size_t j = joint_index(full, name, source + ": lock");
    if (!named.insert(j).second)
      throw std::invalid_argument(source + ": lock: joint '" + name + "' named twice");
    const JointLimits& lim = full.links[j].limits;
    if (q < lim.lower || q > lim.upper) {
      throw std::invalid_argument(source + ": lock: joint '" + name + "': " + number(q) +
                                  " is outside its limits [" + number(lim.lower) + ", " + number(lim.upper) +
                                  "]");
    }
    locked.emplace_back(j, q);
  }
  if (r.chain_base.empty() != r.chain_tip.empty()) {
    throw std::invalid_argument(source + ": chain: needs both base and tip");
  }
  if (!r.chain_tip.empty()) {
    const int base = link_of(robot, r.chain_base, source + ": chain: base");
    const int tip = link_of(robot, r.chain_tip, source + ": chain: tip");
    if (tip < 0)
      throw std::invalid_argument(source + ": chain: tip '" + r.chain_tip + "' is part of the fixed base");
    std::vector<bool> on_path(full.dof(), false);
    int a = tip;
    for (; a != base && a >= 0; a = full.parent(static_cast<std::size_t>(a)))
      on_path[static_cast<std::size_t>(a)] = true;
    if (a != base) {
      throw std::invalid_argument(source + ": chain: link '" + r.chain_tip + "' is not below link '" +
                                  r.chain_base + "'");
    }
    std::size_t frozen = 0;
    for (std::size_t i = 0; i < full.dof(); ++i) {
      if (!on_path[i] && !named.count(i)) {
        locked.emplace_back(i, 0.0);
        ++frozen;
      }
    }
    out.notes.push_back("chain " + r.chain_base + " -> " + r.chain_tip + ": " + std::to_string(frozen) +
                        " joint(s) off the chain frozen at 0 (their bodies' mass kept)");
  }
  if (!r.lock.empty()) {
    std::string list;
    for (const auto& [name, q] : r.lock) list += (list.empty() ? "" : ", ") + name + " = " + number(q);
    out.notes.push_back("locked: " + list);
  }
  if (locked.empty()) {
    out.model = full;
    for (std::size_t i = 0; i < full.dof(); ++i) out.full_joint.push_back(i);
  } else {
    ReducedModel reduced = lock_joints(full, locked);
    out.model = std::move(reduced.model);
    out.full_joint = std::move(reduced.full_joint);
  }
  for (const UrdfMimic& m : robot.mimic) {
    for (const Link& l : out.model.links) {
      if (l.joint_name == m.joint) {
        throw std::invalid_argument(source + ": joint '" + m.joint + "' mimics joint '" + m.follows +
                                    "': mimic joints are not supported (lock it: lock: {" + m.joint +
                                    ": VALUE})");
      }
    }
  }
  validate(out.model, source, /*allow_triangle_violation=*/!r.strict);
  return out;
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

LoadedRobot load_robot_spec(const std::string& spec, const RobotReduction& extra) {
  Spec s;
  if (is_yaml_spec(spec)) {
    s = parse_spec(spec);
  } else {
    s.file = spec;
  }
  RobotReduction& r = s.reduction;
  r.lock.insert(r.lock.end(), extra.lock.begin(), extra.lock.end());
  if (!extra.chain_tip.empty() || !extra.chain_base.empty()) {
    r.chain_base = extra.chain_base;
    r.chain_tip = extra.chain_tip;
  }
  r.strict = r.strict || extra.strict;
  const std::string source = ends_with(s.file, ".urdf") ? s.file : "robot '" + s.file + "'";
  return reduce(load_plain(s.file, r.strict), r, source);
}

LoadedRobot load_robot_spec(const std::string& spec) { return load_robot_spec(spec, RobotReduction{}); }

Model load_robot(const std::string& name_or_path) { return load_robot_spec(name_or_path).model; }

std::string robot_spec(const std::string& file, const RobotReduction& r) {
  YAML::Emitter out;
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "file" << YAML::Value << file;
  if (!r.lock.empty()) {
    out << YAML::Key << "lock" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, q] : r.lock) out << YAML::Key << name << YAML::Value << YAML::Precision(17) << q;
    out << YAML::EndMap;
  }
  if (!r.chain_tip.empty()) {
    out << YAML::Key << "chain" << YAML::Value << YAML::BeginMap << YAML::Key << "base" << YAML::Value
        << r.chain_base << YAML::Key << "tip" << YAML::Value << r.chain_tip << YAML::EndMap;
  }
  if (r.strict) out << YAML::Key << "strict" << YAML::Value << true;
  out << YAML::EndMap;
  return out.c_str();
}

}  // namespace ntvarm
