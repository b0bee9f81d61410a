// Robots by name: the built-in models of ntvarm_core, the URDF files shipped in robots/, and robot
// specifications that reduce a URDF tree (lock joints, take a chain).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ntvarm/io/urdf.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// Every name load_robot() accepts besides paths: builtin_robot_names() and the shipped URDF robots
/// ("panda").
std::vector<std::string> robot_names();

/// Path of a shipped URDF robot by name (for example "panda" -> <source>/robots/panda.urdf); throws
/// std::invalid_argument for a name that is not a shipped URDF robot.
std::string shipped_robot_path(const std::string& name);

/// How to reduce a robot's tree before use.
struct RobotReduction {
  /// Joints frozen at a position (joint name, position in rad or m).
  std::vector<std::pair<std::string, double>> lock;
  /// The serial chain from chain_base to chain_tip (link names; URDF links welded to a moving link, and the
  /// root for the fixed base, are accepted); empty = the whole tree. Joints off that chain are frozen at
  /// their `lock` position or 0, keeping their bodies' mass.
  std::string chain_base, chain_tip;
  bool strict = false;  // UrdfOptions::strict

  bool empty() const { return lock.empty() && chain_base.empty() && chain_tip.empty() && !strict; }
};

struct LoadedRobot {
  Model model;
  /// For each joint of model, its name in the full tree (model.links[i].joint_name) and index there.
  std::vector<std::size_t> full_joint;
  Model full;                         // the tree before the reduction
  std::string root;                   // the fixed base's link
  std::vector<UrdfFrame> frames;      // every link of the file and the link of `full` it is welded to
  std::vector<std::string> notes;     // ignored on loading (UrdfRobot::notes) and what the reduction did
  std::vector<std::string> warnings;  // UrdfRobot::warnings
};

/// A robot specification is one of
///  - a name from robot_names(), or a path ending in ".urdf";
///  - a YAML mapping, inline ("{file: arm.urdf, lock: {finger: 0.02}}") or a path ending in ".yaml":
///    `file` (a name or a .urdf path, relative to the YAML file's folder), optional `lock` (a mapping of
///    joint name to position), `chain` ({base: LINK, tip: LINK}) and `strict` (bool).
/// Throws std::invalid_argument naming the problem. The model passes validate(); mimic joints are refused
/// unless locked or off the chain.
LoadedRobot load_robot_spec(const std::string& spec);

/// load_robot_spec(name_or_path) with an explicit reduction applied on top of the specification's own.
LoadedRobot load_robot_spec(const std::string& spec, const RobotReduction& reduction);

/// load_robot_spec(name_or_path).model. Throws std::invalid_argument listing the known names for an
/// unknown one.
Model load_robot(const std::string& name_or_path);

/// The YAML text of a specification for `file` with `reduction` (the inverse of the parsing above).
std::string robot_spec(const std::string& file, const RobotReduction& reduction);

}  // namespace ntvarm
