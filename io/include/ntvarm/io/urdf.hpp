// Reading a robot's kinematic tree from a URDF file into a Model.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// The most moving joints a robot may have: the bus carries at most this many (idl/ntvarm.idl MAX_JOINTS).
inline constexpr std::size_t kMaxRobotJoints = 16;

struct UrdfOptions {
  /// Refuse what otherwise loads with a warning (an inertia breaking the triangle inequality).
  bool strict = false;
  std::size_t max_joints = kMaxRobotJoints;
};

/// A URDF link and where it ended up: welded into model link `model_link` (kBaseParent: the fixed base) with
/// its frame at `frame` in that link's frame.
struct UrdfFrame {
  std::string name;
  int model_link = kBaseParent;
  Placement frame;
};

struct UrdfMimic {
  std::string joint;    // the mimicking joint
  std::string follows;  // the joint it mimics
};

struct UrdfRobot {
  Model model;
  std::string root;                   // the URDF's root link (the fixed base)
  std::vector<UrdfFrame> frames;      // every URDF link reached from the root
  std::vector<UrdfMimic> mimic;       // mimic joints (in the model as free joints; load_robot refuses them)
  std::vector<std::string> notes;     // what was ignored, and why that is harmless
  std::vector<std::string> warnings;  // what loads but is doubtful (refused under UrdfOptions::strict)
};

/// Reads the kinematic tree of a URDF robot.
///
/// Links joined by fixed joints are merged into one rigid body (masses, centres of mass and inertias
/// combined). Each moving joint (revolute, continuous, prismatic) becomes one Link whose parent is the body
/// it leaves; links are numbered by a depth-first walk from the root (urdfdom's order of the child joints). A
/// joint's `origin` (composed with the fixed joints before it) is the placement, its normalised `axis` the
/// axis, its `limit` the limits (continuous joints have no position limits). Inertial `origin` rpy rotates
/// the inertia into the link frame. Fixed links after the last link give Model::tool when they form a
/// single chain. Bodies fixed to the root are the base: their inertial is ignored (a note). An effort or
/// velocity limit of 0 means none from the file (a note). Gravity is {0, 0, -9.81}.
///
/// Throws std::invalid_argument, with a message naming the file and, where it applies, the link and field,
/// for: a missing or unreadable file, malformed XML or URDF (a joint naming a missing link among them), a
/// cycle, more moving joints than options.max_joints, a negative mass, a moving body of zero mass, a
/// negative principal moment of inertia, a zero axis, inconsistent position limits, an unsupported joint
/// type (floating, planar), no moving joint; and, under options.strict, an inertia that breaks the triangle
/// inequality (otherwise a warning with the link and the amount).
UrdfRobot read_urdf(const std::string& path, const UrdfOptions& options = {});

/// read_urdf on the text of a URDF file; `source` names it in messages.
UrdfRobot read_urdf_text(const std::string& text, const std::string& source, const UrdfOptions& options = {});

/// read_urdf(path).model, refusing mimic joints. The result passes validate(model, path, true).
Model load_urdf(const std::string& path);

}  // namespace ntvarm
