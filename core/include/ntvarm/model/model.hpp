// A constant description of a manipulator whose links form a kinematic tree (a serial chain being the
// common case): links, joints and mass properties.
//
// Conventions (see README "Conventions"):
//  - Link i (0-based here, the thesis's link i+1) carries the frame of joint i. `placement` is that frame
//    relative to the parent link's frame when q_i = 0 (URDF's joint origin); the joint moves the link about
//    or along `axis`, a unit vector in the link's own frame.
//  - Links are stored in depth-first order (Pinocchio's and Featherstone's convention): a link's parent
//    comes before it and every subtree is a contiguous range of indices. A serial chain is the special case
//    parent(i) = i - 1.
//  - Mass properties are expressed in the link frame.
//  - `gravity` is the gravitational acceleration in the base frame (for example {0, -9.8, 0}).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ntvarm/model/spatial.hpp"

namespace ntvarm {

enum class JointType { Revolute, Prismatic };

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

/// Parent index of a link attached to the fixed base.
inline constexpr int kBaseParent = -1;
/// Link::parent's default: the link is the child of the one before it (of the base for the first), so a
/// serial chain is written without parent indices.
inline constexpr int kPreviousLink = -2;

struct Link {
  std::string name;
  std::string joint_name;
  JointType joint_type = JointType::Revolute;
  Placement placement;  // joint frame in the parent link frame at q = 0
  Vec3 axis = Vec3::UnitZ();
  RigidBodyInertia inertia;
  JointLimits limits;
  /// Index of the parent link in Model::links (smaller than this link's), kBaseParent, or kPreviousLink.
  int parent = kPreviousLink;
};

struct Model {
  std::string name;
  std::vector<Link> links;
  Vec3 gravity{0.0, 0.0, -9.81};
  /// Fixed frame of the tool (end effector) in the last link's frame.
  Placement tool;

  std::size_t dof() const { return links.size(); }

  /// Parent of link i (Link::parent with kPreviousLink resolved): an index below i, or kBaseParent.
  int parent(std::size_t i) const {
    const int p = links[i].parent;
    return p == kPreviousLink ? static_cast<int>(i) - 1 : p;
  }
  /// True when every link's parent is the link before it.
  bool is_chain() const {
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (parent(i) != static_cast<int>(i) - 1) return false;
    }
    return true;
  }
};

/// subtree_end[i] = one past the last link of the subtree rooted at link i (links are in depth-first order,
/// so that subtree is [i, subtree_end[i])). Writes into `out` (resized only when its size differs).
void subtree_ends(const Model& model, std::vector<int>& out);

/// True when link a is link b or one of b's ancestors, given subtree_ends().
inline bool supports(const std::vector<int>& subtree_end, std::size_t a, std::size_t b) {
  return a <= b && static_cast<int>(b) < subtree_end[a];
}

/// Number of inertial parameters per link in the regressor ordering.
inline constexpr int kParametersPerLink = 10;

/// Per-link inertial parameter vector, ordered [m, m c_x, m c_y, m c_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]
/// with the inertia taken about the link-frame origin (the ordering Pinocchio uses).
Eigen::Matrix<double, 10, 1> inertial_parameters(const RigidBodyInertia& inertia);
RigidBodyInertia inertia_from_parameters(const Eigen::Matrix<double, 10, 1>& parameters);

/// Stacked parameters of every link (10 n), and the inverse operation.
Eigen::VectorXd inertial_parameters(const Model& model);
Model with_inertial_parameters(Model model, const Eigen::VectorXd& parameters);

/// Throws std::invalid_argument naming the link and field when the model is not physically valid:
/// a parent index that breaks the depth-first order, a non-positive mass, a non-symmetric or
/// non-positive-semi-definite inertia about the centre of mass, a zero axis, or non-finite numbers; and,
/// with `allow_triangle_violation` false, an inertia violating the triangle inequality.
/// `source` (a file name, or "built-in") is part of the message.
void validate(const Model& model, const std::string& source, bool allow_triangle_violation = false);

/// By how much link i's principal moments violate the triangle inequality: max(0, I3 - I1 - I2) for
/// ascending moments I1 <= I2 <= I3 (0 for a physically consistent body).
double triangle_violation(const RigidBodyInertia& inertia);

}  // namespace ntvarm
