// Builds an Orocos KDL chain from an ntvarm Model: KDL is the independent oracle for the dynamics tests and
// the peer in bench_dynamics. Each link becomes one segment whose joint rotates (or slides) about the link
// axis through the link-frame origin and whose tip frame is the link frame, so KDL's segment inertia
// (expressed in the tip frame) is the link inertia as stored in the Model.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/tree.hpp>

#include "ntvarm/model/model.hpp"

namespace ntvarm::testing {

inline KDL::Vector to_kdl(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

inline KDL::Segment kdl_segment(const Link& link) {
  const Placement& p = link.placement;
  const Mat3& r = p.rotation;
  const KDL::Frame tip(
      KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
      to_kdl(p.translation));
  const KDL::Vector axis_in_parent = to_kdl(r * link.axis);
  const KDL::Joint joint =
      link.joint_type == JointType::Revolute
          ? KDL::Joint(link.joint_name, to_kdl(p.translation), axis_in_parent, KDL::Joint::RotAxis)
          : KDL::Joint(link.joint_name, to_kdl(p.translation), axis_in_parent, KDL::Joint::TransAxis);
  const Mat3& ic = link.inertia.inertia_com;
  const KDL::RigidBodyInertia inertia(
      link.inertia.mass, to_kdl(link.inertia.com),
      KDL::RotationalInertia(ic(0, 0), ic(1, 1), ic(2, 2), ic(0, 1), ic(0, 2), ic(1, 2)));
  return KDL::Segment(link.name, joint, tip, inertia);
}

inline KDL::Chain kdl_chain(const Model& model) {
  KDL::Chain chain;
  for (const Link& link : model.links) chain.addSegment(kdl_segment(link));
  return chain;
}

/// A KDL tree rooted at "root": each link hangs from its parent's segment (KDL numbers the joints in the
/// order segments are added, which is the model's order).
inline KDL::Tree kdl_tree(const Model& model) {
  KDL::Tree tree("root");
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const int p = model.parent(i);
    tree.addSegment(kdl_segment(model.links[i]),
                    p < 0 ? "root" : model.links[static_cast<std::size_t>(p)].name);
  }
  return tree;
}

inline KDL::JntArray to_kdl(const Eigen::VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

}  // namespace ntvarm::testing
