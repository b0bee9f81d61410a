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
    double* const u = detail::ancestor_axes(model, data, chain, k, 6);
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

}  // namespace ntvarm
