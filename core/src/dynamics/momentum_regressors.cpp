#include "ancestor_axes.hpp"
#include "joint_step.hpp"
#include "momentum_split.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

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

}  // namespace

namespace detail {

void link_velocities(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd) {
  joint_sin_cos(model, data, q);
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
    joint_placement(link, joint_kind(link), q(ii), data.joint_sin(ii), data.joint_cos(ii), x);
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
}

void momentum_regressor_blocks(const Model& model, Data& data, const double* qd, const int* links,
                               std::size_t count, double* yp, double* yb) {
  // As in regressor(), with s = X_(k<-j) S_j and r = X_(k<-j) (v_j x S_j),
  //   Y_momentum(j, k) = s^T Yb(v_k),  Y_remainder(j, k) = r^T Yb(v_k) - s^T Yb([0; -g_k])
  // (using -S^T (v x* F) = (v x S)^T F), contracted in closed form by momentum_block / remainder_block.
  // The axes s are carried outwards through every link up to the last one asked for; blocks are formed
  // only for the links asked for, and r only there: a Plücker transform keeps cross products, so
  // r = (X_(k<-j) v_j) x s, and X_(k<-j) v_j = v_k - sum of s_i qd_i over the joints i after j on the way
  // to k (the arrays hold zeros for the joints that do not support k).
  const std::size_t n = model.dof();
  const std::size_t blocks = links == nullptr ? n : count;
  if (blocks == 0) return;
  const std::size_t last = links == nullptr ? n - 1 : static_cast<std::size_t>(links[count - 1]);
  const auto rows = static_cast<Eigen::Index>(n);
  const Eigen::Index ld = data.axis_scratch.rows();
  const bool chain = model.is_chain();
  double* const r = data.axis_scratch.data() + 6 * ld;  // columns 6-11 (ancestor_axes uses 0-5 or tree_axes)
  std::size_t next = 0;                                 // index into links of the next block to form
  for (std::size_t k = 0; k <= last; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    double* const s = ancestor_axes(model, data, chain, k, 6);
    Vec3 s_w, s_v;
    joint_axis(model.links[k], s_w, s_v);
    for (Eigen::Index c = 0; c < 3; ++c) {
      s[c * ld + kk] = s_w(c);
      s[(3 + c) * ld + kk] = s_v(c);
    }
    // Entry k is set above for every link: the links after it carry it outwards.
    if (links != nullptr && static_cast<std::size_t>(links[next]) != k) continue;
    const Vec3& wk = data.angular_velocity[k];
    const Vec3& vk = data.origin_velocity[k];
    Vec3 uw = wk, uv = vk;  // X_(k<-j) v_j, from j = k down
    for (Eigen::Index j = kk; j >= 0; --j) {
      const Vec3 aw(s[j], s[ld + j], s[2 * ld + j]), av(s[3 * ld + j], s[4 * ld + j], s[5 * ld + j]);
      const Vec3 rw = uw.cross(aw), rv = uw.cross(av) + uv.cross(aw);
      for (Eigen::Index c = 0; c < 3; ++c) {
        r[c * ld + j] = rw(c);
        r[(3 + c) * ld + j] = rv(c);
      }
      uw -= qd[j] * aw;
      uv -= qd[j] * av;
    }
    const auto block = static_cast<Eigen::Index>(links == nullptr ? k : next);
    double* const p = yp + 10 * block * rows;
    double* const b = yb + 10 * block * rows;
    momentum_block(wk, vk, kk + 1, s, s + ld, s + 2 * ld, s + 3 * ld, s + 4 * ld, s + 5 * ld, p, p + rows,
                   p + 2 * rows, p + 3 * rows, p + 4 * rows, p + 5 * rows, p + 6 * rows, p + 7 * rows,
                   p + 8 * rows, p + 9 * rows);
    remainder_block(wk, vk, data.origin_acceleration[k], kk + 1, s, s + ld, s + 2 * ld, s + 3 * ld,
                    s + 4 * ld, s + 5 * ld, r, r + ld, r + 2 * ld, r + 3 * ld, r + 4 * ld, r + 5 * ld, b,
                    b + rows, b + 2 * rows, b + 3 * rows, b + 4 * rows, b + 5 * rows, b + 6 * rows,
                    b + 7 * rows, b + 8 * rows, b + 9 * rows);
    ++next;
  }
}

void momentum_and_remainder(const Model& model, Data& data, const double* zeta, double* p, double* b) {
  const std::size_t n = model.dof();
  // H in data.force, F in data.acceleration (scratch here; both are spatial forces).
  // Each link's own momentum I_k v_k and gravity-balancing force I_k [0; -g_k], with zeta_k =
  // [m, h, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] about the link origin: I [w; v] = [I_o w + h x v; m v - h x w].
  for (std::size_t k = 0; k < n; ++k) {
    const double* z = zeta + 10 * k;
    const double m = z[0];
    const Vec3 h(z[1], z[2], z[3]);
    const Vec3& w = data.angular_velocity[k];
    const Vec3& v = data.origin_velocity[k];
    const Vec3& g = data.origin_acceleration[k];
    const Vec3 inertia_w(z[4] * w.x() + z[5] * w.y() + z[7] * w.z(),
                         z[5] * w.x() + z[6] * w.y() + z[8] * w.z(),
                         z[7] * w.x() + z[8] * w.y() + z[9] * w.z());
    Vec6& momentum = data.force[k];
    momentum.head<3>() = inertia_w + h.cross(v);
    momentum.tail<3>() = m * v - h.cross(w);
    Vec6& gravity = data.acceleration[k];
    gravity.head<3>() = g.cross(h);  // h x (-g)
    gravity.tail<3>() = -m * g;
  }
  // Children come after their parent: a reverse sweep completes each subtree before it is projected.
  for (std::size_t k = n; k-- > 0;) {
    const Link& link = model.links[k];
    const JointKind kind = joint_kind(link);
    const Vec6& momentum = data.force[k];
    const Vec6& gravity = data.acceleration[k];
    const Vec3& w = data.angular_velocity[k];
    const Vec3& v = data.origin_velocity[k];
    double r_dot_h = 0.0;  // (v_k x S_k)^T H_k
    switch (kind) {
      case JointKind::RevoluteZ:  // v x S = [w x e_z; v x e_z]
        r_dot_h = w.y() * momentum(0) - w.x() * momentum(1) + v.y() * momentum(3) - v.x() * momentum(4);
        break;
      case JointKind::Revolute:
        r_dot_h = w.cross(link.axis).dot(momentum.head<3>()) + v.cross(link.axis).dot(momentum.tail<3>());
        break;
      case JointKind::Prismatic:
        r_dot_h = w.cross(link.axis).dot(momentum.tail<3>());
        break;
    }
    p[k] = project_force(link, kind, momentum);
    b[k] = r_dot_h - project_force(link, kind, gravity);
    const int parent = model.parent(k);
    if (parent >= 0) {
      const auto pp = static_cast<std::size_t>(parent);
      add_force_to_parent(data.parent_to_link[k], momentum, data.force[pp]);
      add_force_to_parent(data.parent_to_link[k], gravity, data.acceleration[pp]);
    }
  }
}

}  // namespace detail

void momentum_regressors(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd) {
  // p_i = S_i^T H_i with H_i the spatial momentum of the subtree of link i in frame i, and
  // b_i = dK/dq_i - G_i = -S_i^T (v_i x* H_i) - S_i^T (gravity force of that subtree); both linear in the
  // parameters, so that tau = d/dt p - b (7.32).
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::link_velocities(model, data, q, qd);
  data.Y_momentum.setZero();  // rows j > k of block k stay zero
  data.Y_remainder.setZero();
  detail::momentum_regressor_blocks(model, data, qd.data(), nullptr, 0, data.Y_momentum.data(),
                                    data.Y_remainder.data());
}

}  // namespace ntvarm
