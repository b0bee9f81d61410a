// Spatial (6-D) vector algebra for rigid bodies, in Featherstone's notation.
//
// Motion vectors are stacked [angular; linear] = [omega; v] and force vectors [moment; force] = [n; f],
// both referred to the origin of the frame they are expressed in.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ntvarm {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// Motion cross product  a x m  (how motion vector m changes in a frame moving with velocity a).
inline Vec6 cross_motion(const Vec6& a, const Vec6& m) {
  Vec6 r;
  r.head<3>() = a.head<3>().cross(m.head<3>());
  r.tail<3>() = a.head<3>().cross(m.tail<3>()) + a.tail<3>().cross(m.head<3>());
  return r;
}

/// Force cross product  a x* f  (= -(a x)^T f).
inline Vec6 cross_force(const Vec6& a, const Vec6& f) {
  Vec6 r;
  r.head<3>() = a.head<3>().cross(f.head<3>()) + a.tail<3>().cross(f.tail<3>());
  r.tail<3>() = a.head<3>().cross(f.tail<3>());
  return r;
}

/// Placement of a child frame in a parent frame: a point with child coordinates x has parent coordinates
/// rotation * x + translation. `act` maps child-frame spatial vectors into the parent frame, `act_inv` back.
struct Placement {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  static Placement identity() { return {}; }

  Placement operator*(const Placement& child) const {
    return {rotation * child.rotation, rotation * child.translation + translation};
  }
  Placement inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }

  Vec3 act_point(const Vec3& x) const { return rotation * x + translation; }

  Vec6 act_motion(const Vec6& m) const {
    Vec6 r;
    r.head<3>() = rotation * m.head<3>();
    r.tail<3>() = rotation * m.tail<3>() + translation.cross(r.head<3>());
    return r;
  }
  Vec6 act_inv_motion(const Vec6& m) const {
    Vec6 r;
    r.head<3>() = rotation.transpose() * m.head<3>();
    r.tail<3>() = rotation.transpose() * (m.tail<3>() - translation.cross(m.head<3>()));
    return r;
  }
  Vec6 act_force(const Vec6& f) const {
    Vec6 r;
    r.tail<3>() = rotation * f.tail<3>();
    r.head<3>() = rotation * f.head<3>() + translation.cross(r.tail<3>());
    return r;
  }
  Vec6 act_inv_force(const Vec6& f) const {
    Vec6 r;
    r.tail<3>() = rotation.transpose() * f.tail<3>();
    r.head<3>() = rotation.transpose() * (f.head<3>() - translation.cross(f.tail<3>()));
    return r;
  }
  /// 6x6 matrix of act_motion (parent_X_child); its transpose-inverse acts on forces.
  Mat6 motion_matrix() const {
    Mat6 x = Mat6::Zero();
    x.topLeftCorner<3, 3>() = rotation;
    x.bottomRightCorner<3, 3>() = rotation;
    x.bottomLeftCorner<3, 3>() = skew(translation) * rotation;
    return x;
  }
};

/// Mass properties of one rigid body, expressed in its own (link) frame.
struct RigidBodyInertia {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();          // centre of mass in the link frame
  Mat3 inertia_com = Mat3::Zero();  // rotational inertia about the centre of mass, link-frame axes

  /// Rotational inertia about the link-frame origin (parallel-axis theorem; the thesis's T-tilde, 7.43).
  Mat3 inertia_origin() const {
    return inertia_com + mass * (com.squaredNorm() * Mat3::Identity() - com * com.transpose());
  }

  /// Spatial momentum / force of this body for spatial velocity or acceleration m (about the frame origin).
  Vec6 apply(const Vec6& m) const {
    const Vec3 w = m.head<3>();
    const Vec3 v = m.tail<3>();
    Vec6 h;
    h.tail<3>() = mass * v - mass * com.cross(w);  // m (v + w x c)
    h.head<3>() = inertia_origin() * w + mass * com.cross(v);
    return h;
  }

  Mat6 matrix() const {
    Mat6 i = Mat6::Zero();
    const Mat3 c = skew(com);
    i.topLeftCorner<3, 3>() = inertia_origin();
    i.topRightCorner<3, 3>() = mass * c;
    i.bottomLeftCorner<3, 3>() = -mass * c;
    i.bottomRightCorner<3, 3>() = mass * Mat3::Identity();
    return i;
  }
};

}  // namespace ntvarm
