#include <algorithm>

#include "joint_step.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

using BodyRegressor = Eigen::Matrix<double, 6, 10>;

// The joint's motion subspace as (angular, linear) 3-vectors.
inline void joint_axis(const Link& link, Vec3& u_w, Vec3& u_v) {
  if (link.joint_type == JointType::Revolute) {
    u_w = link.axis;
    u_v.setZero();
  } else {
    u_w.setZero();
    u_v = link.axis;
  }
}

// Joint axes u_j (j < count), stored as six arrays over j (angular x, y, z, linear x, y, z), carried from
// a link's frame into its child's, placed at (r, t): u <- X^-1 u. A plain loop over j that vectorizes.
void axes_to_child(const Mat3& r, const Vec3& t, Eigen::Index count, double* __restrict wx_,
                   double* __restrict wy_, double* __restrict wz_, double* __restrict vx_,
                   double* __restrict vy_, double* __restrict vz_) {
  const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2),
               r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2), tx = t.x(), ty = t.y(), tz = t.z();
  for (Eigen::Index j = 0; j < count; ++j) {
    const double wx = wx_[j], wy = wy_[j], wz = wz_[j];
    const double lx = vx_[j] - (ty * wz - tz * wy);
    const double ly = vy_[j] - (tz * wx - tx * wz);
    const double lz = vz_[j] - (tx * wy - ty * wx);
    wx_[j] = r00 * wx + r10 * wy + r20 * wz;
    wy_[j] = r01 * wx + r11 * wy + r21 * wz;
    wz_[j] = r02 * wx + r12 * wy + r22 * wz;
    vx_[j] = r00 * lx + r10 * ly + r20 * lz;
    vy_[j] = r01 * lx + r11 * ly + r21 * lz;
    vz_[j] = r02 * lx + r12 * ly + r22 * lz;
  }
}

// Rows j < count of column block k of Y from the axes u_j in link k's frame and link k's motion (w, dw, a):
//   u^T Yb_k = [u_v . a,  w x (w x u_v) - dw x u_v + a x u_w,  sym(u_w, dw) + sym(u_w x w, w)],
// written to the ten columns y0..y9 (the column pointers are separate restrict parameters so that the
// loop vectorizes without run-time alias checks).
void regressor_block(const Vec3& w_, const Vec3& dw_, const Vec3& a_, Eigen::Index count,
                     const double* __restrict uwx, const double* __restrict uwy, const double* __restrict uwz,
                     const double* __restrict uvx, const double* __restrict uvy, const double* __restrict uvz,
                     double* __restrict y0, double* __restrict y1, double* __restrict y2,
                     double* __restrict y3, double* __restrict y4, double* __restrict y5,
                     double* __restrict y6, double* __restrict y7, double* __restrict y8,
                     double* __restrict y9) {
  const double w0 = w_.x(), w1 = w_.y(), w2 = w_.z(), d0 = dw_.x(), d1 = dw_.y(), d2 = dw_.z(), a0 = a_.x(),
               a1 = a_.y(), a2 = a_.z();
  const double ww = w0 * w0 + w1 * w1 + w2 * w2;
  for (Eigen::Index j = 0; j < count; ++j) {
    const double wx = uwx[j], wy = uwy[j], wz = uwz[j];
    const double vx = uvx[j], vy = uvy[j], vz = uvz[j];
    y0[j] = vx * a0 + vy * a1 + vz * a2;
    // w x (w x u_v) = w (w . u_v) - u_v |w|^2
    const double wv = w0 * vx + w1 * vy + w2 * vz;
    y1[j] = w0 * wv - vx * ww - (d1 * vz - d2 * vy) + (a1 * wz - a2 * wy);
    y2[j] = w1 * wv - vy * ww - (d2 * vx - d0 * vz) + (a2 * wx - a0 * wz);
    y3[j] = w2 * wv - vz * ww - (d0 * vy - d1 * vx) + (a0 * wy - a1 * wx);
    // e = u_w x w
    const double ex = wy * w2 - wz * w1;
    const double ey = wz * w0 - wx * w2;
    const double ez = wx * w1 - wy * w0;
    y4[j] = wx * d0 + ex * w0;
    y5[j] = wx * d1 + wy * d0 + ex * w1 + ey * w0;
    y6[j] = wy * d1 + ey * w1;
    y7[j] = wx * d2 + wz * d0 + ex * w2 + ez * w0;
    y8[j] = wy * d2 + wz * d1 + ey * w2 + ez * w1;
    y9[j] = wz * d2 + ez * w2;
  }
}

// For a body with parameters (m, h, I) about its origin and motion [w; v]:
//   u^T Yb([w; v]) = [u_v . v,  v x u_w + u_v x w,  sym(u_w, w)].
// Rows j < count of a column block of Y_momentum from the axes s_j.
void momentum_block(const Vec3& w_, const Vec3& v_, Eigen::Index count, const double* __restrict swx,
                    const double* __restrict swy, const double* __restrict swz, const double* __restrict svx,
                    const double* __restrict svy, const double* __restrict svz, double* __restrict y0,
                    double* __restrict y1, double* __restrict y2, double* __restrict y3,
                    double* __restrict y4, double* __restrict y5, double* __restrict y6,
                    double* __restrict y7, double* __restrict y8, double* __restrict y9) {
  const double w0 = w_.x(), w1 = w_.y(), w2 = w_.z(), v0 = v_.x(), v1 = v_.y(), v2 = v_.z();
  for (Eigen::Index j = 0; j < count; ++j) {
    const double ax = swx[j], ay = swy[j], az = swz[j], lx = svx[j], ly = svy[j], lz = svz[j];
    y0[j] = lx * v0 + ly * v1 + lz * v2;
    y1[j] = (v1 * az - v2 * ay) + (ly * w2 - lz * w1);
    y2[j] = (v2 * ax - v0 * az) + (lz * w0 - lx * w2);
    y3[j] = (v0 * ay - v1 * ax) + (lx * w1 - ly * w0);
    y4[j] = ax * w0;
    y5[j] = ax * w1 + ay * w0;
    y6[j] = ay * w1;
    y7[j] = ax * w2 + az * w0;
    y8[j] = ay * w2 + az * w1;
    y9[j] = az * w2;
  }
}

// Rows j < count of a column block of Y_remainder: r_j^T Yb([w; v]) - s_j^T Yb([0; -g]) with
//   u^T Yb([0; -g]) = [-u_v . g,  -g x u_w,  0].
void remainder_block(const Vec3& w_, const Vec3& v_, const Vec3& g_, Eigen::Index count,
                     const double* __restrict swx, const double* __restrict swy, const double* __restrict swz,
                     const double* __restrict svx, const double* __restrict svy, const double* __restrict svz,
                     const double* __restrict rwx, const double* __restrict rwy, const double* __restrict rwz,
                     const double* __restrict rvx, const double* __restrict rvy, const double* __restrict rvz,
                     double* __restrict y0, double* __restrict y1, double* __restrict y2,
                     double* __restrict y3, double* __restrict y4, double* __restrict y5,
                     double* __restrict y6, double* __restrict y7, double* __restrict y8,
                     double* __restrict y9) {
  const double w0 = w_.x(), w1 = w_.y(), w2 = w_.z(), v0 = v_.x(), v1 = v_.y(), v2 = v_.z(), g0 = g_.x(),
               g1 = g_.y(), g2 = g_.z();
  for (Eigen::Index j = 0; j < count; ++j) {
    const double ax = rwx[j], ay = rwy[j], az = rwz[j], lx = rvx[j], ly = rvy[j], lz = rvz[j];
    const double sx = swx[j], sy = swy[j], sz = swz[j];
    y0[j] = lx * v0 + ly * v1 + lz * v2 + (svx[j] * g0 + svy[j] * g1 + svz[j] * g2);
    y1[j] = (v1 * az - v2 * ay) + (ly * w2 - lz * w1) + (g1 * sz - g2 * sy);
    y2[j] = (v2 * ax - v0 * az) + (lz * w0 - lx * w2) + (g2 * sx - g0 * sz);
    y3[j] = (v0 * ay - v1 * ax) + (lx * w1 - ly * w0) + (g0 * sy - g1 * sx);
    y4[j] = ax * w0;
    y5[j] = ax * w1 + ay * w0;
    y6[j] = ay * w1;
    y7[j] = ax * w2 + az * w0;
    y8[j] = ay * w2 + az * w1;
    y9[j] = az * w2;
  }
}

// The joint axes of link k and its ancestors in link k's frame, as `arrays` arrays over the joint index j
// (groups of six: angular x, y, z, linear x, y, z) with zeros for the joints that do not support link k;
// entry k is left for the caller. A chain carries one set of arrays outwards in place. In a tree each link
// starts from a copy of its parent's, which a later sibling needs unchanged.
double* ancestor_axes(const Model& model, Data& data, bool chain, std::size_t k, int arrays) {
  const Eigen::Index ld = data.axis_scratch.rows();
  const auto kk = static_cast<Eigen::Index>(k);
  const Placement& x = data.parent_to_link[k];
  if (chain) {
    double* const u = data.axis_scratch.data();
    for (int g = 0; k > 0 && g < arrays; g += 6) {
      double* const a = u + g * ld;
      axes_to_child(x.rotation, x.translation, kk, a, a + ld, a + 2 * ld, a + 3 * ld, a + 4 * ld, a + 5 * ld);
    }
    return u;
  }
  double* const u = data.tree_axes.data() + arrays * ld * kk;
  const int p = model.parent(k);
  const Eigen::Index kept = p + 1;  // entries 0..p: the parent's ancestors (zeros for the others)
  for (int c = 0; c < arrays; ++c) {
    double* const column = u + c * ld;
    if (p >= 0) std::copy_n(data.tree_axes.data() + arrays * ld * p + c * ld, kept, column);
    std::fill(column + kept, column + kk, 0.0);
  }
  for (int g = 0; p >= 0 && g < arrays; g += 6) {
    double* const a = u + g * ld;
    axes_to_child(x.rotation, x.translation, kept, a, a + ld, a + 2 * ld, a + 3 * ld, a + 4 * ld, a + 5 * ld);
  }
  return u;
}

}  // namespace

BodyRegressor body_regressor(const Vec6& m) {
  // Columns follow inertial_parameters(): [m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], h = m c, inertia
  // about the frame origin; I m = [I_o w + h x v ; m v - h x w].
  const Vec3 w = m.head<3>();
  const Vec3 v = m.tail<3>();
  BodyRegressor y = BodyRegressor::Zero();
  y.block<3, 1>(3, 0) = v;
  y.block<3, 3>(0, 1) = -skew(v);
  y.block<3, 3>(3, 1) = skew(w);
  y(0, 4) = w.x();
  y(0, 5) = w.y();
  y(1, 5) = w.x();
  y(1, 6) = w.y();
  y(0, 7) = w.z();
  y(2, 7) = w.x();
  y(1, 8) = w.z();
  y(2, 8) = w.y();
  y(2, 9) = w.z();
  return y;
}

const Eigen::MatrixXd& regressor(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                                 const VectorRef& qdd) {
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  detail::joint_sin_cos(model, data, q);
  detail::link_accelerations<true>(model, data, q, qd, qdd);
  const std::size_t n = model.dof();
  const Eigen::Index rows = data.Y.rows();
  // Row j, column block k (k >= j) of Y is S_j^T X*_(j<-k) Yb_k = u_j^T Yb_k with u_j = X_(k<-j) S_j
  // (Atkeson, An and Hollerbach, 1986): carry the joint axes outwards instead of ten force columns
  // inwards. Yb_k, the body regressor of link k, maps its parameters (m, h = m c, I about the origin) to the
  // force about the origin,
  //   f = m a + dw x h + w x (w x h),   n = I dw + w x (I w) + h x a,
  // which regressor_block contracts with u_j in closed form: no 6 x 10 matrix is formed. The axes of all
  // joints j <= k are kept as arrays over j, so each step is a vectorizable loop over j that writes
  // contiguous runs of Y's columns.
  // In a tree, only the joints that support link k (its ancestors) have non-zero rows in block k.
  const bool chain = model.is_chain();
  const Eigen::Index ld = data.axis_scratch.rows();
  data.Y.setZero();  // rows j > k of block k stay zero; one fill is cheaper than many short ones
  for (std::size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    double* const u = ancestor_axes(model, data, chain, k, 6);
    const Link& link = model.links[k];
    const bool revolute = link.joint_type == JointType::Revolute;
    for (Eigen::Index c = 0; c < 3; ++c) {
      u[c * ld + kk] = revolute ? link.axis(c) : 0.0;
      u[(3 + c) * ld + kk] = revolute ? 0.0 : link.axis(c);
    }
    double* const y = data.Y.data() + 10 * kk * rows;
    regressor_block(data.angular_velocity[k], data.angular_acceleration[k], data.origin_acceleration[k],
                    kk + 1, u, u + ld, u + 2 * ld, u + 3 * ld, u + 4 * ld, u + 5 * ld, y, y + rows,
                    y + 2 * rows, y + 3 * rows, y + 4 * rows, y + 5 * rows, y + 6 * rows, y + 7 * rows,
                    y + 8 * rows, y + 9 * rows);
  }
  return data.Y;
}

void momentum_regressors(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd) {
  // p_i = S_i^T H_i with H_i the spatial momentum of the subtree of link i in frame i, and
  // b_i = dK/dq_i - G_i = -S_i^T (v_i x* H_i) - S_i^T (gravity force of that subtree); both linear in the
  // parameters, so that tau = d/dt p - b (7.32). As in regressor(), with s = X_(k<-j) S_j and
  // r = X_(k<-j) (v_j x S_j),
  //   Y_momentum(j, k) = s^T Yb(v_k),  Y_remainder(j, k) = r^T Yb(v_k) - s^T Yb([0; -g_k])
  // (using -S^T (v x* F) = (v x S)^T F), contracted in closed form by momentum_block / remainder_block.
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::joint_sin_cos(model, data, q);
  const std::size_t n = model.dof();
  // Velocities and gravity in the link frames, each from the parent's.
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Link& link = model.links[i];
    const int p = model.parent(i);
    const auto pp = static_cast<std::size_t>(p);
    Vec3 w = p < 0 ? Vec3(Vec3::Zero()) : data.angular_velocity[pp];
    Vec3 v = p < 0 ? Vec3(Vec3::Zero()) : data.origin_velocity[pp];
    Vec3 g = p < 0 ? model.gravity : data.origin_acceleration[pp];
    Placement& x = data.parent_to_link[i];
    detail::joint_placement(link, detail::joint_kind(link), q(ii), data.joint_sin(ii), data.joint_cos(ii), x);
    const Vec3 lever = v - x.translation.cross(w);
    w = x.rotation.transpose() * w;
    v = x.rotation.transpose() * lever;
    g = x.rotation.transpose() * g;
    if (link.joint_type == JointType::Revolute) {
      w += qd(ii) * link.axis;
    } else {
      v += qd(ii) * link.axis;
    }
    data.angular_velocity[i] = w;
    data.origin_velocity[i] = v;
    data.origin_acceleration[i] = g;  // here: gravity in link i frame
  }
  const Eigen::Index rows = data.Y_momentum.rows();
  const Eigen::Index ld = data.axis_scratch.rows();
  const bool chain = model.is_chain();
  data.Y_momentum.setZero();  // rows j > k of block k stay zero
  data.Y_remainder.setZero();
  for (std::size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    double* const s = ancestor_axes(model, data, chain, k, 12);  // columns 0-5: s_j, 6-11: r_j
    double* const r = s + 6 * ld;
    Vec3 s_w, s_v;
    joint_axis(model.links[k], s_w, s_v);
    const Vec3& wk = data.angular_velocity[k];
    const Vec3& vk = data.origin_velocity[k];
    const Vec3 r_w = wk.cross(s_w);  // v_k x S_k (motion cross product)
    const Vec3 r_v = wk.cross(s_v) + vk.cross(s_w);
    for (Eigen::Index c = 0; c < 3; ++c) {
      s[c * ld + kk] = s_w(c);
      s[(3 + c) * ld + kk] = s_v(c);
      r[c * ld + kk] = r_w(c);
      r[(3 + c) * ld + kk] = r_v(c);
    }
    double* const p = data.Y_momentum.data() + 10 * kk * rows;
    double* const b = data.Y_remainder.data() + 10 * kk * rows;
    momentum_block(wk, vk, kk + 1, s, s + ld, s + 2 * ld, s + 3 * ld, s + 4 * ld, s + 5 * ld, p, p + rows,
                   p + 2 * rows, p + 3 * rows, p + 4 * rows, p + 5 * rows, p + 6 * rows, p + 7 * rows,
                   p + 8 * rows, p + 9 * rows);
    remainder_block(wk, vk, data.origin_acceleration[k], kk + 1, s, s + ld, s + 2 * ld, s + 3 * ld,
                    s + 4 * ld, s + 5 * ld, r, r + ld, r + 2 * ld, r + 3 * ld, r + 4 * ld, r + 5 * ld, b,
                    b + rows, b + 2 * rows, b + 3 * rows, b + 4 * rows, b + 5 * rows, b + 6 * rows,
                    b + 7 * rows, b + 8 * rows, b + 9 * rows);
  }
}

}  // namespace ntvarm
