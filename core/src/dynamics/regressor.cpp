#include "ancestor_axes.hpp"
#include "joint_step.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

using BodyRegressor = Eigen::Matrix<double, 6, 10>;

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

// The chain's step of regressor(): carries the axes u_j (j < count) from the parent's frame into link k's,
// placed at (r, t), in place (u <- X^-1 u, as axes_to_child), and contracts each with link k's motion
// (w, dw, a) into rows j of block k (as regressor_block), in one pass over j: each axis is loaded once and
// the two loops' overheads are paid once.
void carry_axes_and_block(const Mat3& r, const Vec3& t, const Vec3& w_, const Vec3& dw_, const Vec3& a_,
                          Eigen::Index count, double* __restrict uwx, double* __restrict uwy,
                          double* __restrict uwz, double* __restrict uvx, double* __restrict uvy,
                          double* __restrict uvz, double* __restrict y0, double* __restrict y1,
                          double* __restrict y2, double* __restrict y3, double* __restrict y4,
                          double* __restrict y5, double* __restrict y6, double* __restrict y7,
                          double* __restrict y8, double* __restrict y9) {
  const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2),
               r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2), tx = t.x(), ty = t.y(), tz = t.z();
  const double w0 = w_.x(), w1 = w_.y(), w2 = w_.z(), d0 = dw_.x(), d1 = dw_.y(), d2 = dw_.z(), a0 = a_.x(),
               a1 = a_.y(), a2 = a_.z();
  const double ww = w0 * w0 + w1 * w1 + w2 * w2;
  for (Eigen::Index j = 0; j < count; ++j) {
    const double px = uwx[j], py = uwy[j], pz = uwz[j];
    const double lx = uvx[j] - (ty * pz - tz * py);
    const double ly = uvy[j] - (tz * px - tx * pz);
    const double lz = uvz[j] - (tx * py - ty * px);
    const double wx = r00 * px + r10 * py + r20 * pz;
    const double wy = r01 * px + r11 * py + r21 * pz;
    const double wz = r02 * px + r12 * py + r22 * pz;
    const double vx = r00 * lx + r10 * ly + r20 * lz;
    const double vy = r01 * lx + r11 * ly + r21 * lz;
    const double vz = r02 * lx + r12 * ly + r22 * lz;
    uwx[j] = wx;
    uwy[j] = wy;
    uwz[j] = wz;
    uvx[j] = vx;
    uvy[j] = vy;
    uvz[j] = vz;
    y0[j] = vx * a0 + vy * a1 + vz * a2;
    const double wv = w0 * vx + w1 * vy + w2 * vz;
    y1[j] = w0 * wv - vx * ww - (d1 * vz - d2 * vy) + (a1 * wz - a2 * wy);
    y2[j] = w1 * wv - vy * ww - (d2 * vx - d0 * vz) + (a2 * wx - a0 * wz);
    y3[j] = w2 * wv - vz * ww - (d0 * vy - d1 * vx) + (a0 * wy - a1 * wx);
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

// Row k of block k for a revolute joint about link k's own z axis: regressor_block's formulas with u = e_z
// (u_w = e_z, u_v = 0), where every term with a zero factor drops out exactly.
void own_z_axis_row(const Vec3& w, const Vec3& dw, const Vec3& a, double* y, Eigen::Index rows) {
  const double w0 = w.x(), w1 = w.y(), w2 = w.z();
  y[0] = 0.0;
  y[rows] = a.y();
  y[2 * rows] = -a.x();
  y[3 * rows] = 0.0;
  y[4 * rows] = -w1 * w0;  // e = e_z x w = (-w1, w0, 0)
  y[5 * rows] = -w1 * w1 + w0 * w0;
  y[6 * rows] = w0 * w1;
  y[7 * rows] = dw.x() + -w1 * w2;
  y[8 * rows] = dw.y() + w0 * w2;
  y[9 * rows] = dw.z();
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
    double* const y = data.Y.data() + 10 * kk * rows;
    const Link& link = model.links[k];
    if (chain) {
      // One pass over the ancestors' axes (carried in place), then the joint's own row.
      double* const u = data.axis_scratch.data();
      const Placement& x = data.parent_to_link[k];
      carry_axes_and_block(x.rotation, x.translation, data.angular_velocity[k], data.angular_acceleration[k],
                           data.origin_acceleration[k], kk, u, u + ld, u + 2 * ld, u + 3 * ld, u + 4 * ld,
                           u + 5 * ld, y, y + rows, y + 2 * rows, y + 3 * rows, y + 4 * rows, y + 5 * rows,
                           y + 6 * rows, y + 7 * rows, y + 8 * rows, y + 9 * rows);
      const bool revolute = link.joint_type == JointType::Revolute;
      for (Eigen::Index c = 0; c < 3; ++c) {
        u[c * ld + kk] = revolute ? link.axis(c) : 0.0;
        u[(3 + c) * ld + kk] = revolute ? 0.0 : link.axis(c);
      }
      if (detail::joint_kind(link) == detail::JointKind::RevoluteZ) {
        own_z_axis_row(data.angular_velocity[k], data.angular_acceleration[k], data.origin_acceleration[k],
                       y + kk, rows);
      } else {
        double* const o = u + kk;
        double* const yo = y + kk;
        regressor_block(data.angular_velocity[k], data.angular_acceleration[k], data.origin_acceleration[k],
                        1, o, o + ld, o + 2 * ld, o + 3 * ld, o + 4 * ld, o + 5 * ld, yo, yo + rows,
                        yo + 2 * rows, yo + 3 * rows, yo + 4 * rows, yo + 5 * rows, yo + 6 * rows,
                        yo + 7 * rows, yo + 8 * rows, yo + 9 * rows);
      }
      continue;
    }
    double* const u = detail::ancestor_axes(model, data, chain, k, 6);
    const bool revolute = link.joint_type == JointType::Revolute;
    for (Eigen::Index c = 0; c < 3; ++c) {
      u[c * ld + kk] = revolute ? link.axis(c) : 0.0;
      u[(3 + c) * ld + kk] = revolute ? 0.0 : link.axis(c);
    }
    regressor_block(data.angular_velocity[k], data.angular_acceleration[k], data.origin_acceleration[k],
                    kk + 1, u, u + ld, u + 2 * ld, u + 3 * ld, u + 4 * ld, u + 5 * ld, y, y + rows,
                    y + 2 * rows, y + 3 * rows, y + 4 * rows, y + 5 * rows, y + 6 * rows, y + 7 * rows,
                    y + 8 * rows, y + 9 * rows);
  }
  return data.Y;
}

}  // namespace ntvarm
