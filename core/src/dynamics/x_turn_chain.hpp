// Newton-Euler for a serial chain whose every joint is revolute about its link's own z axis and whose every
// fixed placement rotation is a turn about the parent's x axis (DH and modified-DH frames, URDFs with
// rpy = (alpha, 0, 0): every joint of the PUMA and the Panda). The link rotation R = P Rz(q) then applies as
// two plane rotations, P's about x and Rz's about z (8 multiplications per vector instead of 9 plus the 12
// that form R), and the whole recursion runs in scalars with the parent's motion and the child's force in
// registers. Which path a call takes is decided per call from the model (x_turn_chain), so a Model may be
// changed between calls; other chains and trees take the general recursions.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

#include "joint_step.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::detail {

/// True when the model is a serial chain of revolute joints about e_z whose placement rotations have the
/// exact x row and column of a turn about x ((1, 0, 0), as every DH twist, rpy angle about x or quaternion
/// about x gives them). The y-z block is used as it is, so no rounding of its entries is assumed.
inline bool x_turn_chain(const Model& model) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  constexpr std::uint64_t one = std::bit_cast<std::uint64_t>(1.0);
  std::uint64_t mismatch = 0;  // OR of every violated condition: one branch for the whole chain
  const std::size_t n = model.dof();
  for (std::size_t i = 0; i < n; ++i) {
    const Link& link = model.links[i];
    const double* p = link.placement.rotation.data();  // column-major
    const double* a = link.axis.data();
    // +0 and -0 both count as zero (the shift drops the sign bit).
    mismatch |= (bits(p[0]) ^ one) |
                ((bits(p[1]) | bits(p[2]) | bits(p[3]) | bits(p[6]) | bits(a[0]) | bits(a[1])) << 1) |
                (bits(a[2]) ^ one);
    mismatch |=
        static_cast<std::uint64_t>(link.joint_type != JointType::Revolute) |
        static_cast<std::uint64_t>(link.parent != kPreviousLink && link.parent != static_cast<int>(i) - 1);
  }
  return mismatch == 0;
}

/// v <- R^T v = Rz(q)^T P^T v for the placement rotation P with y-z block [[p11, p12], [p21, p22]] and
/// c = cos q, s = sin q: a vector of the parent's frame in the link's (T: double, or a vector of doubles
/// that holds several such vectors).
template <class T>
NTVARM_HOT_INLINE void x_turn_to_child(T p11, T p21, T p12, T p22, T c, T s, T& x, T& y, T& z) {
  const T py = p11 * y + p21 * z;
  const T pz = p12 * y + p22 * z;
  const T px = x;
  x = c * px + s * py;
  y = c * py - s * px;
  z = pz;
}

/// The same with P given by its column-major entries p.
NTVARM_HOT_INLINE void x_turn_to_child(const double* p, double c, double s, double& x, double& y, double& z) {
  x_turn_to_child(p[4], p[5], p[7], p[8], c, s, x, y, z);
}

/// v <- R v = P Rz(q) v: a vector of the link's frame in the parent's.
NTVARM_HOT_INLINE void x_turn_to_parent(const double* p, double c, double s, double& x, double& y,
                                        double& z) {
  const double rx = c * x - s * y;
  const double ry = s * x + c * y;
  const double rz = z;
  x = rx;
  y = p[4] * ry + p[7] * rz;
  z = p[5] * ry + p[8] * rz;
}

inline bool zero_translation(const Vec3& t) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  return ((bits(t.x()) | bits(t.y()) | bits(t.z())) << 1) == 0;
}

/// Where x_turn_link_accelerations puts link i's motion by default: data.angular_velocity[i],
/// data.angular_acceleration[i], data.origin_acceleration[i], as link_accelerations does.
struct StoreLinkMotion {
  Data& data;
  NTVARM_HOT_INLINE void operator()(std::size_t i, double w0, double w1, double w2, double d0, double d1,
                                    double d2, double a0, double a1, double a2) const {
    double* const w = data.angular_velocity[i].data();
    double* const dw = data.angular_acceleration[i].data();
    double* const a = data.origin_acceleration[i].data();
    w[0] = w0, w[1] = w1, w[2] = w2;
    dw[0] = d0, dw[1] = d1, dw[2] = d2;
    a[0] = a0, a[1] = a1, a[2] = a2;
  }
};

/// The forward pass of link_accelerations for an x_turn_chain: per link i, in its frame, the angular
/// velocity w, angular acceleration dw and origin acceleration a (gravity included) handed to
/// sink(i, w0, w1, w2, dw0, dw1, dw2, a0, a1, a2), without forming data.parent_to_link. Needs
/// data.joint_sin/cos. kMoving = false is the static case qd = qdd = 0 (w = dw = 0). T: double, or a
/// vector of doubles with every number in all lanes (for a caller that goes on in vectors).
template <bool kMoving, class T = double, class Sink>
NTVARM_HOT_INLINE void x_turn_link_accelerations(const Model& model, Data& data, const double* qd,
                                                 const double* qdd, Sink sink) {
  const std::size_t n = model.dof();
  const double* const sn = data.joint_sin.data();
  const double* const cs = data.joint_cos.data();
  const auto splat = [](double x) -> T {
    if constexpr (std::is_same_v<T, double>) {
      return x;
    } else {
      return T{x, x};
    }
  };
  // The parent's motion in its frame; the base is at rest, accelerating upwards against gravity (3.2.2).
  T w0 = splat(0.0), w1 = w0, w2 = w0, d0 = w0, d1 = w0, d2 = w0;
  T a0 = splat(-model.gravity.x()), a1 = splat(-model.gravity.y()), a2 = splat(-model.gravity.z());
  for (std::size_t i = 0; i < n; ++i) {
    const Link& link = model.links[i];
    const double* p = link.placement.rotation.data();
    const Vec3& t = link.placement.translation;
    const T c = splat(cs[i]), s = splat(sn[i]);
    // Origin acceleration carried from the parent: a + dw x t + w x (w x t), parent frame.
    if (kMoving && !zero_translation(t)) {
      const T tx = splat(t.x()), ty = splat(t.y()), tz = splat(t.z());
      const T ex = w1 * tz - w2 * ty, ey = w2 * tx - w0 * tz, ez = w0 * ty - w1 * tx;
      a0 = (a0 + (d1 * tz - d2 * ty)) + (w1 * ez - w2 * ey);
      a1 = (a1 + (d2 * tx - d0 * tz)) + (w2 * ex - w0 * ez);
      a2 = (a2 + (d0 * ty - d1 * tx)) + (w0 * ey - w1 * ex);
    }
    const T p11 = splat(p[4]), p21 = splat(p[5]), p12 = splat(p[7]), p22 = splat(p[8]);
    x_turn_to_child(p11, p21, p12, p22, c, s, a0, a1, a2);
    if (kMoving) {
      x_turn_to_child(p11, p21, p12, p22, c, s, w0, w1, w2);
      x_turn_to_child(p11, p21, p12, p22, c, s, d0, d1, d2);
      const T v = splat(qd[i]);
      // dw += w x e_z v + e_z qdd, w += e_z v
      d0 = d0 + w1 * v;
      d1 = d1 - w0 * v;
      d2 = d2 + splat(qdd[i]);
      w2 = w2 + v;
    }
    sink(i, w0, w1, w2, d0, d1, d2, a0, a1, a2);
  }
}

/// The backward pass of Newton-Euler for an x_turn_chain after x_turn_link_accelerations (StoreLinkMotion):
/// each link's force and moment about its origin (3.10-3.12),
///   F = m (a + dw x c + w x (w x c)),  N = Ic dw + w x (Ic w) + c x F,
/// plus what its child's joint transmits (3.13-3.14), carried along the chain in registers; tau_k is the z
/// component of the moment (S = e_z). Fills data.tau and data.force.
template <bool kMoving>
NTVARM_HOT_INLINE void x_turn_forces(const Model& model, Data& data) {
  const std::size_t n = model.dof();
  const double* const sn = data.joint_sin.data();
  const double* const cs = data.joint_cos.data();
  double* const tau = data.tau.data();
  // The child's transmitted force [moment; force] in the child's frame (none beyond the last link).
  double n0 = 0.0, n1 = 0.0, n2 = 0.0, f0 = 0.0, f1 = 0.0, f2 = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    const RigidBodyInertia& in = model.links[k].inertia;
    const double* a = data.origin_acceleration[k].data();
    const double cx = in.com.x(), cy = in.com.y(), cz = in.com.z(), m = in.mass;
    double bx, by, bz, mx, my, mz;  // the body's own force and moment
    if (kMoving) {
      const double* w = data.angular_velocity[k].data();
      const double* dw = data.angular_acceleration[k].data();
      const double w0 = w[0], w1 = w[1], w2 = w[2], d0 = dw[0], d1 = dw[1], d2 = dw[2];
      const double ex = w1 * cz - w2 * cy, ey = w2 * cx - w0 * cz, ez = w0 * cy - w1 * cx;  // w x c
      bx = m * ((a[0] + (d1 * cz - d2 * cy)) + (w1 * ez - w2 * ey));
      by = m * ((a[1] + (d2 * cx - d0 * cz)) + (w2 * ex - w0 * ez));
      bz = m * ((a[2] + (d0 * cy - d1 * cx)) + (w0 * ey - w1 * ex));
      const double* i = in.inertia_com.data();  // symmetric
      const double iw0 = i[0] * w0 + i[3] * w1 + i[6] * w2;
      const double iw1 = i[1] * w0 + i[4] * w1 + i[7] * w2;
      const double iw2 = i[2] * w0 + i[5] * w1 + i[8] * w2;
      mx = ((i[0] * d0 + i[3] * d1 + i[6] * d2) + (w1 * iw2 - w2 * iw1)) + (cy * bz - cz * by);
      my = ((i[1] * d0 + i[4] * d1 + i[7] * d2) + (w2 * iw0 - w0 * iw2)) + (cz * bx - cx * bz);
      mz = ((i[2] * d0 + i[5] * d1 + i[8] * d2) + (w0 * iw1 - w1 * iw0)) + (cx * by - cy * bx);
    } else {
      bx = m * a[0];
      by = m * a[1];
      bz = m * a[2];
      mx = cy * bz - cz * by;
      my = cz * bx - cx * bz;
      mz = cx * by - cy * bx;
    }
    if (k + 1 < n) {
      // The child's force in this frame: X*_(k<-k+1) f = [R n + t x (R F); R F].
      const Link& child = model.links[k + 1];
      const double* p = child.placement.rotation.data();
      const double c = cs[k + 1], s = sn[k + 1];
      x_turn_to_parent(p, c, s, f0, f1, f2);
      x_turn_to_parent(p, c, s, n0, n1, n2);
      const Vec3& t = child.placement.translation;
      const double tx = t.x(), ty = t.y(), tz = t.z();
      n0 += ty * f2 - tz * f1;
      n1 += tz * f0 - tx * f2;
      n2 += tx * f1 - ty * f0;
      n0 += mx;
      n1 += my;
      n2 += mz;
      f0 += bx;
      f1 += by;
      f2 += bz;
    } else {
      n0 = mx;
      n1 = my;
      n2 = mz;
      f0 = bx;
      f1 = by;
      f2 = bz;
    }
    double* const f = data.force[k].data();
    f[0] = n0;
    f[1] = n1;
    f[2] = n2;
    f[3] = f0;
    f[4] = f1;
    f[5] = f2;
    tau[k] = n2;
  }
}

}  // namespace ntvarm::detail
