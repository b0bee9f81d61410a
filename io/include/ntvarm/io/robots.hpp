// Robots by name: the built-in models of ntvarm_core and the URDF files shipped in robots/.
#pragma once

#include <string>
#include <vector>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// Every name load_robot() accepts besides paths: builtin_robot_names() and the shipped URDF robots
/// ("panda").
std::vector<std::string> robot_names();

/// Path of a shipped URDF robot by name (for example "panda" -> <source>/robots/panda.urdf); throws
/// std::invalid_argument for a name that is not a shipped URDF robot.
std::string shipped_robot_path(const std::string& name);

/// A path ending in ".urdf" is loaded with load_urdf(); otherwise the name of a built-in or shipped robot.
/// Throws std::invalid_argument listing the known names for an unknown one. The result passes validate().
Model load_robot(const std::string& name_or_path);

}  // namespace ntvarm
