// A constant description of a serial (open-chain) manipulator: links, joints and mass properties.
//
// Conventions (see README "Conventions"):
//  - Link i (0-based here, the thesis's link i+1) carries the frame of joint i. `placement` is that frame
//    relative to the parent link's frame when q_i = 0 (URDF's joint origin); the joint moves the link about
//    or along `axis`, a unit vector in the link's own frame.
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

struct Link {
  std::string name;
  std::string joint_name;
  JointType joint_type = JointType::Revolute;
  Placement placement;  // joint frame in the parent link frame at q = 0
  Vec3 axis = Vec3::UnitZ();
  RigidBodyInertia inertia;
  JointLimits limits;
};

struct Model {
  std::string name;
  std::vector<Link> links;
  Vec3 gravity{0.0, 0.0, -9.81};
  /// Fixed frame of the tool (end effector) in the last link's frame.
  Placement tool;

  std::size_t dof() const { return links.size(); }
};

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
/// a non-positive mass, a non-symmetric or non-positive-definite inertia about the centre of mass,
/// an inertia violating the triangle inequality, a zero axis, or non-finite numbers.
/// `source` (a file name, or "built-in") is part of the message.
void validate(const Model& model, const std::string& source);

}  // namespace ntvarm
