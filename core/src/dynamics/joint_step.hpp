// Per-joint kinematics shared by the recursions: the placement of a link in its parent at q_i, with a fast
// path for the common revolute joint about the link's own z axis (DH frames, most URDFs). There the motion
// subspace is the unit vector e_z, so S^T f is the z component of the moment and the joint rotation only
// mixes the first two columns of the fixed placement.
#pragma once

#include <bit>
#include <cstdint>

#include "hot_inline.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"
#include "sin_cos.hpp"

namespace ntvarm::detail {

enum class JointKind { RevoluteZ, Revolute, Prismatic };

inline JointKind joint_kind(const Link& link) {
  if (link.joint_type == JointType::Prismatic) return JointKind::Prismatic;
  const Vec3& a = link.axis;
  return a.x() == 0.0 && a.y() == 0.0 && a.z() == 1.0 ? JointKind::RevoluteZ : JointKind::Revolute;
}

// fixed_rotation runs per link and call in the regressor, on the bits of the numbers: a few integer
// operations instead of a floating-point compare and branch per entry.
constexpr std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// The fixed rotation P of a revolute-z joint's placement when it is the identity or a quarter turn about x
/// (DH twists of +-90 degrees, URDF rpy = (+-pi/2, 0, 0): every joint of the PUMA and the Panda). The link's
/// rotation R = P Rz(q) then applies as a signed permutation and a plane rotation (6 operations instead of
/// 15): the regressor carries its ancestors' axes so. General covers every other joint and placement.
enum class FixedRotation : unsigned char { General, Identity, QuarterTurnX, MinusQuarterTurnX };

/// In the y-z block, entries within this of 0 or +-1 count as exactly that: cos(pi/2) rounds to 6.1e-17 and
/// a URDF's quaternion to 2.2e-16. Dropping them changes each rotated component by at most 2e-15 of the
/// vector's length, the size of the recursion's own rounding and far inside the 1e-12 the tests hold it to.
inline constexpr double kRotationSnap = 1e-15;

/// fixed_rotation's test of the y-z block alone, for a placement whose x row and column are already known to
/// be exact (x_turn_chain). On positive doubles the bit patterns are ordered like the values, so
/// |x - v| <= kRotationSnap is an unsigned range check.
NTVARM_HOT_INLINE FixedRotation quarter_turn_kind(const double* p) {  // p: column-major
  const auto small = [](double x) { return (bits(x) << 1) <= (bits(kRotationSnap) << 1); };
  const auto near_one = [](double x) {  // x in [1 - snap, 1 + snap]
    return bits(x) - bits(1.0 - kRotationSnap) <= bits(1.0 + kRotationSnap) - bits(1.0 - kRotationSnap);
  };
  const auto near_minus_one = [](double x) {  // x in [-1 - snap, -1 + snap]: larger bits further from 0
    return bits(x) - bits(-1.0 + kRotationSnap) <= bits(-1.0 - kRotationSnap) - bits(-1.0 + kRotationSnap);
  };
  const double c1 = p[4], s1 = p[5], minus_s2 = p[7], c2 = p[8];  // the block [[c1, -s2], [s1, c2]]
  if (small(c1) & small(c2)) {
    if (near_one(s1) & near_minus_one(minus_s2)) return FixedRotation::QuarterTurnX;
    if (near_minus_one(s1) & near_one(minus_s2)) return FixedRotation::MinusQuarterTurnX;
    return FixedRotation::General;
  }
  return near_one(c1) & near_one(c2) & small(s1) & small(minus_s2) ? FixedRotation::Identity
                                                                   : FixedRotation::General;
}

/// A turn about x built from a DH twist, rpy angles or a quaternion has exact zeros and a one outside its
/// y-z block; only the block is compared with a tolerance.
NTVARM_HOT_INLINE FixedRotation fixed_rotation(const Link& link, JointKind kind) {
  const double* p = link.placement.rotation.data();  // column-major
  if (kind != JointKind::RevoluteZ ||
      ((bits(p[0]) ^ bits(1.0)) | ((bits(p[1]) | bits(p[2]) | bits(p[3]) | bits(p[6])) << 1)) != 0)
    return FixedRotation::General;
  return quarter_turn_kind(p);
}

/// R^T v for R = P Rz(q) with P of kind F (not General), c = cos q, s = sin q: a vector of the parent's
/// frame in the link's. P^T v is a signed permutation, Rz^T (x, y, z) = (c x + s y, c y - s x, z).
/// (T: double, or a vector of doubles.)
template <FixedRotation F, class T>
NTVARM_HOT_INLINE void to_child(T c, T s, T x, T y, T z, T& ox, T& oy, T& oz) {
  if constexpr (F == FixedRotation::Identity) {
    ox = c * x + s * y;
    oy = c * y - s * x;
    oz = z;
  } else if constexpr (F == FixedRotation::QuarterTurnX) {  // P^T v = (x, z, -y)
    ox = c * x + s * z;
    oy = c * z - s * x;
    oz = -y;
  } else {  // P^T v = (x, -z, y)
    ox = c * x - s * z;
    oy = -(c * z + s * x);
    oz = y;
  }
}

/// sin q_i and cos q_i of every joint into data.joint_sin / joint_cos, ahead of the recursion (q is
/// contiguous: VectorRef has unit inner stride).
template <class Q>
NTVARM_HOT_INLINE void joint_sin_cos(const Model& model, Data& data, const Q& q) {
  sin_cos(q.data(), model.dof(), data.joint_sin.data(), data.joint_cos.data());
}

/// x = placement * joint(q_i): the frame of link i in its parent's frame, using data.joint_sin/cos for
/// revolute joints.
NTVARM_HOT_INLINE void joint_placement(const Link& link, JointKind kind, double q, double s, double c,
                                       Placement& x) {
  const Mat3& p = link.placement.rotation;
  switch (kind) {
    case JointKind::RevoluteZ:
      x.rotation.col(0) = c * p.col(0) + s * p.col(1);
      x.rotation.col(1) = c * p.col(1) - s * p.col(0);
      x.rotation.col(2) = p.col(2);
      x.translation = link.placement.translation;
      return;
    case JointKind::Revolute: {
      // Rodrigues' formula directly: cheaper than going through Eigen::AngleAxis on the hot path.
      const Vec3& a = link.axis;
      Mat3 r = (1.0 - c) * (a * a.transpose());
      r.diagonal().array() += c;
      r(0, 1) -= s * a.z();
      r(1, 0) += s * a.z();
      r(0, 2) += s * a.y();
      r(2, 0) -= s * a.y();
      r(1, 2) -= s * a.x();
      r(2, 1) += s * a.x();
      x.rotation.noalias() = p * r;
      x.translation = link.placement.translation;
      return;
    }
    case JointKind::Prismatic:
      x.rotation = p;
      x.translation = link.placement.translation + p * (link.axis * q);
      return;
  }
}

/// The joint's motion subspace S = [angular; linear] in the link frame.
inline Vec6 joint_motion_subspace(const Link& link) {
  Vec6 s = Vec6::Zero();
  if (link.joint_type == JointType::Revolute) {
    s.head<3>() = link.axis;
  } else {
    s.tail<3>() = link.axis;
  }
  return s;
}

/// True when the placement's translation is exactly zero (coincident joint frames, e.g. a spherical wrist):
/// the recursions then skip lever-arm terms that are exactly zero anyway.
inline bool zero_offset(const Placement& x) {
  return x.translation.x() == 0.0 && x.translation.y() == 0.0 && x.translation.z() == 0.0;
}

/// S^T f for a spatial force f = [moment; force] in the link frame.
NTVARM_HOT_INLINE double project_force(const Link& link, JointKind kind, const Vec6& f) {
  switch (kind) {
    case JointKind::RevoluteZ:
      return f(2);
    case JointKind::Revolute:
      return link.axis.dot(f.head<3>());
    case JointKind::Prismatic:
      return link.axis.dot(f.tail<3>());
  }
  return 0.0;
}

/// f_parent += X*_(parent<-link) f: a spatial force of link frame x carried into the parent frame.
NTVARM_HOT_INLINE void add_force_to_parent(const Placement& x, const Vec6& f, Vec6& parent) {
  const Vec3 force = x.rotation * f.tail<3>();
  parent.tail<3>() += force;
  if (zero_offset(x)) {
    parent.head<3>() += x.rotation * f.head<3>();
  } else {
    parent.head<3>() += x.rotation * f.head<3>() + x.translation.cross(force);
  }
}

/// The forward pass of Newton-Euler in the link frames with 3-vectors (Luh, Walker and Paul's form of
/// 3.6-3.9): fills data.parent_to_link and, per link, the angular velocity w, angular acceleration dw and the
/// acceleration of the link-frame origin, with gravity as an upward acceleration of the base (3.2.2). Each
/// link takes its parent's motion (links are in depth-first order, so the parent is already done).
/// Spatial quantities follow from these (the spatial acceleration is [dw; a - w x v]), and the body forces
/// computed from them are those of the 6-D recursion up to round-off, with fewer operations.
/// kMoving = false is the static case qd = qdd = 0. Needs data.joint_sin/cos (joint_sin_cos).
template <bool kMoving, class Q>
NTVARM_HOT_INLINE void link_accelerations(const Model& model, Data& data, const Q& q, const Q& qd,
                                          const Q& qdd) {
  const std::size_t n = model.dof();
  const Vec3 zero = Vec3::Zero();
  const Vec3 base_acceleration = -model.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Link& link = model.links[i];
    const JointKind kind = joint_kind(link);
    const int p = model.parent(i);
    // Motion of the parent, in the parent frame (the base is at rest, accelerating upwards against gravity).
    const auto parent = static_cast<std::size_t>(p);
    const Vec3& w = p >= 0 && kMoving ? data.angular_velocity[parent] : zero;
    const Vec3& dw = p >= 0 && kMoving ? data.angular_acceleration[parent] : zero;
    const Vec3& a = p >= 0 ? data.origin_acceleration[parent] : base_acceleration;
    Placement& x = data.parent_to_link[i];
    joint_placement(link, kind, q(ii), data.joint_sin(ii), data.joint_cos(ii), x);
    const Mat3& r = x.rotation;
    // Origin acceleration carried from the parent: a + dw x t + w x (w x t), parent frame.
    Vec3 a_i;
    if (kMoving && p >= 0 && !zero_offset(x)) {
      const Vec3& t = x.translation;
      a_i.noalias() = r.transpose() * (a + dw.cross(t) + w.cross(w.cross(t)));
    } else {
      a_i.noalias() = r.transpose() * a;
    }
    if (kMoving) {
      Vec3 w_i, dw_i;
      if (p >= 0) {
        w_i.noalias() = r.transpose() * w;
        dw_i.noalias() = r.transpose() * dw;
      } else {
        w_i.setZero();
        dw_i.setZero();
      }
      const double v = qd(ii), acc = qdd(ii);
      switch (kind) {
        case JointKind::RevoluteZ:  // dw += w x e_z v + e_z acc, w += e_z v
          dw_i.x() += w_i.y() * v;
          dw_i.y() -= w_i.x() * v;
          dw_i.z() += acc;
          w_i.z() += v;
          break;
        case JointKind::Revolute:
          dw_i += v * w_i.cross(link.axis) + acc * link.axis;
          w_i += v * link.axis;
          break;
        case JointKind::Prismatic:  // Coriolis 2 w x (axis v) and the joint's own acceleration
          a_i += (2.0 * v) * w_i.cross(link.axis) + acc * link.axis;
          break;
      }
      data.angular_velocity[i] = w_i;
      data.angular_acceleration[i] = dw_i;
    }
    data.origin_acceleration[i] = a_i;
  }
}

}  // namespace ntvarm::detail
