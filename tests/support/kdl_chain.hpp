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

#include "ntvarm/model/model.hpp"

namespace ntvarm::testing {

inline KDL::Vector to_kdl(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

inline KDL::Chain kdl_chain(const Model& model) {
  KDL::Chain chain;
  for (const Link& link : model.links) {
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
    chain.addSegment(KDL::Segment(link.name, joint, tip, inertia));
  }
  return chain;
}

inline KDL::JntArray to_kdl(const Eigen::VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

}  // namespace ntvarm::testing
