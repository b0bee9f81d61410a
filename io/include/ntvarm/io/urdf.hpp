// Reading a serial manipulator from a URDF file into a Model.
#pragma once

#include <string>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// Loads the serial chain of a URDF robot.
///
/// Starting at the root, links joined by fixed joints are merged into one rigid body (masses, centres of
/// mass and inertias combined); the moving joints (revolute, continuous, prismatic) must form a single path.
/// Each moving joint becomes one Link: its `origin` (composed with any fixed joints before it) is the
/// placement, its normalised `axis` the axis, its `limit` the limits (continuous joints have no position
/// limits). Inertial `origin` rpy rotates the inertia into the link frame. Fixed links after the last
/// moving joint give Model::tool when they form a single chain (the frame of its last link). Bodies fixed to
/// the root are the base and carry no dynamics. Gravity is {0, 0, -9.81}.
///
/// Throws std::invalid_argument, with a message naming the file and, where it applies, the link and field,
/// for: a missing or unreadable file, malformed XML or URDF, negative (or, for a moving body, zero) mass,
/// an inertia that is not positive semi-definite or violates the triangle inequality, a zero axis,
/// inconsistent limits, an unsupported joint type (floating, planar), a branching tree, no moving joint.
/// The result passes validate().
Model load_urdf(const std::string& path);

}  // namespace ntvarm
