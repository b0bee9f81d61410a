#include "joint_step.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

// Spatial forces F_i (i < count), stored as six arrays over i (moment x, y, z, force x, y, z), carried from
// a link's frame into its parent's, the link placed at (r, t): F <- X* F. A loop over i that vectorizes.
void forces_to_parent(const Mat3& r, const Vec3& t, Eigen::Index count, double* __restrict nx_,
                      double* __restrict ny_, double* __restrict nz_, double* __restrict fx_,
                      double* __restrict fy_, double* __restrict fz_) {
  const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2),
               r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2), tx = t.x(), ty = t.y(), tz = t.z();
  for (Eigen::Index i = 0; i < count; ++i) {
    const double nx = nx_[i], ny = ny_[i], nz = nz_[i], fx = fx_[i], fy = fy_[i], fz = fz_[i];
    const double gx = r00 * fx + r01 * fy + r02 * fz;
    const double gy = r10 * fx + r11 * fy + r12 * fz;
    const double gz = r20 * fx + r21 * fy + r22 * fz;
    fx_[i] = gx;
    fy_[i] = gy;
    fz_[i] = gz;
    nx_[i] = r00 * nx + r01 * ny + r02 * nz + (ty * gz - tz * gy);
    ny_[i] = r10 * nx + r11 * ny + r12 * nz + (tz * gx - tx * gz);
    nz_[i] = r20 * nx + r21 * ny + r22 * nz + (tx * gy - ty * gx);
  }
}

// m_i = s_w . n_i + s_v . f_i for i < count: the joint's share S^T F of each force.
void project_forces(const Vec3& s_w, const Vec3& s_v, Eigen::Index count, const double* __restrict nx,
                    const double* __restrict ny, const double* __restrict nz, const double* __restrict fx,
                    const double* __restrict fy, const double* __restrict fz, double* __restrict m) {
  const double a0 = s_w.x(), a1 = s_w.y(), a2 = s_w.z(), b0 = s_v.x(), b1 = s_v.y(), b2 = s_v.z();
  for (Eigen::Index i = 0; i < count; ++i) {
    m[i] = (a0 * nx[i] + a1 * ny[i] + a2 * nz[i]) + (b0 * fx[i] + b1 * fy[i] + b2 * fz[i]);
  }
}

}  // namespace

const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& data, const VectorRef& q) {
  // Composite-rigid-body algorithm (Featherstone) with the composite bodies kept as inertial parameters
  // about the link origin (mass m, first moment h = m c, rotational inertia I): they add linearly, and
  // moving one into the parent frame (child placed at rotation R, translation t) is, with g = R h,
  //   h' = g + m t,   I' = R I R^T + m (|t|^2 1 - t t^T) - (g t^T + t g^T) + 2 (t . g) 1
  // (the parallel-axis theorem for a shifted, rotated body), with no 6 x 6 products.
  detail::check_size(model, q, "q");
  detail::joint_sin_cos(model, data, q);
  const std::size_t n = model.dof();
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Link& link = model.links[i];
    detail::joint_placement(link, detail::joint_kind(link), q(ii), data.joint_sin(ii), data.joint_cos(ii),
                            data.parent_to_link[i]);
    data.composite_mass[i] = link.inertia.mass;
    data.composite_first_moment[i] = link.inertia.mass * link.inertia.com;
    data.composite_rotational_inertia[i] = link.inertia.inertia_origin();
  }
  for (std::size_t i = n; i-- > 0;) {
    const int p = model.parent(i);
    if (p < 0) continue;
    const auto pp = static_cast<std::size_t>(p);
    const Placement& x = data.parent_to_link[i];
    const double m = data.composite_mass[i];
    const Vec3& t = x.translation;
    const Vec3 g = x.rotation * data.composite_first_moment[i];
    Mat3 inertia = x.rotation * data.composite_rotational_inertia[i] * x.rotation.transpose();
    inertia.noalias() -= m * (t * t.transpose()) + g * t.transpose() + t * g.transpose();
    inertia.diagonal().array() += m * t.squaredNorm() + 2.0 * t.dot(g);
    data.composite_mass[pp] += m;
    data.composite_first_moment[pp] += g + m * t;
    data.composite_rotational_inertia[pp] += inertia;
  }
  // Column i of M: the force F_i = Ic_i S_i that accelerating joint i alone needs, carried down towards the
  // base; M_ji = S_j^T F_i in frame j for every ancestor j of i, and 0 when neither supports the other.
  // For a body (m, h, I) and motion [w; v], I [w; v] = [I w + h x v; m v - h x w]. Going down from the
  // tips, the forces of all columns in a child's subtree (a contiguous range, depth-first order) are
  // carried into frame j together.
  subtree_ends(model, data.subtree_end);
  if (!model.is_chain()) data.M.setZero();  // pairs in different branches stay zero
  const Eigen::Index ld = data.axis_scratch.rows();
  double* const f = data.axis_scratch.data();
  double* const nx = f;
  double* const ny = f + ld;
  double* const nz = f + 2 * ld;
  double* const fx = f + 3 * ld;
  double* const fy = f + 4 * ld;
  double* const fz = f + 5 * ld;
  for (std::size_t j = n; j-- > 0;) {
    const auto jj = static_cast<Eigen::Index>(j);
    const Link& link = model.links[j];
    const auto end = static_cast<Eigen::Index>(data.subtree_end[j]);
    const Eigen::Index outboard = end - jj - 1;  // columns i = j + 1 .. end - 1, the links j supports
    if (outboard > 0) {
      for (Eigen::Index c = jj + 1; c < end; c = data.subtree_end[static_cast<std::size_t>(c)]) {
        const Placement& x = data.parent_to_link[static_cast<std::size_t>(c)];
        const Eigen::Index count = data.subtree_end[static_cast<std::size_t>(c)] - c;
        forces_to_parent(x.rotation, x.translation, count, nx + c, ny + c, nz + c, fx + c, fy + c, fz + c);
      }
      const Eigen::Index i0 = jj + 1;
      double* const column = data.M.col(jj).data() + i0;
      if (detail::joint_kind(link) == detail::JointKind::RevoluteZ) {
        for (Eigen::Index i = 0; i < outboard; ++i) column[i] = nz[i0 + i];
      } else {
        const Vec6 s = detail::joint_motion_subspace(link);
        project_forces(s.head<3>(), s.tail<3>(), outboard, nx + i0, ny + i0, nz + i0, fx + i0, fy + i0,
                       fz + i0, column);
      }
      for (Eigen::Index i = i0; i < end; ++i) data.M(jj, i) = data.M(i, jj);
    }
    const Vec3& h = data.composite_first_moment[j];
    Vec3 moment, force;
    if (link.joint_type == JointType::Revolute) {
      moment = data.composite_rotational_inertia[j] * link.axis;
      force = -h.cross(link.axis);
    } else {
      moment = h.cross(link.axis);
      force = data.composite_mass[j] * link.axis;
    }
    nx[jj] = moment.x();
    ny[jj] = moment.y();
    nz[jj] = moment.z();
    fx[jj] = force.x();
    fy[jj] = force.y();
    fz[jj] = force.z();
    data.M(jj, jj) = link.joint_type == JointType::Revolute ? link.axis.dot(moment) : link.axis.dot(force);
  }
  return data.M;
}

const Eigen::MatrixXd& inertia_matrix_jacobian_sum(const Model& model, Data& data, const VectorRef& q) {
  // M = sum_k J_ck^T diag(m_k I, T_k) J_ck with the centre-of-mass Jacobian of (3.1 / 7.16), all in the base
  // frame; independent of the spatial-algebra recursions above.
  forward_kinematics(model, data, q);
  const std::size_t n = model.dof();
  data.M.setZero();
  for (std::size_t k = 0; k < n; ++k) {  // the joints that move link k: k and its ancestors
    const RigidBodyInertia& in = model.links[k].inertia;
    const Vec3 com = data.base_to_link[k].act_point(in.com);
    const Mat3 r = data.base_to_link[k].rotation;
    const Mat3 inertia_world = r * in.inertia_com * r.transpose();
    data.jacobian.setZero();
    for (int a = static_cast<int>(k); a >= 0; a = model.parent(static_cast<std::size_t>(a))) {
      const auto j = static_cast<std::size_t>(a);
      const Vec3 z = data.base_to_link[j].rotation * model.links[j].axis;
      const auto jj = static_cast<Eigen::Index>(j);
      if (model.links[j].joint_type == JointType::Revolute) {
        data.jacobian.block<3, 1>(0, jj) = z.cross(com - data.base_to_link[j].translation);
        data.jacobian.block<3, 1>(3, jj) = z;
      } else {
        data.jacobian.block<3, 1>(0, jj) = z;
      }
    }
    auto lin = data.jacobian.topRows<3>();
    const auto ang = data.jacobian.bottomRows<3>();
    data.M.noalias() += in.mass * lin.transpose() * lin;
    lin.noalias() = inertia_world * ang;  // reuses the linear rows: no temporary for the triple product
    data.M.noalias() += ang.transpose() * lin;
  }
  return data.M;
}

void inertia_matrix_derivatives(const Model& model, Data& data, const VectorRef& q) {
  // With M_ij = S_i^T Ic_j S_j in the base frame when i supports j (is j or one of its ancestors; Ic_j:
  // composite inertia of j's subtree) and M_ij = 0 when neither supports the other,
  // dS_j/dq_m = S_m x S_j and dI_l/dq_m = S_m x* I_l - I_l S_m x when m supports l. For i supporting j:
  //   m on the path from i to j:   (S_i x S_m)^T Ic_j S_j
  //   m in j's subtree, m != j:    (S_i x S_m)^T Ic_m S_j + S_i^T Ic_m (S_j x S_m)
  //   otherwise:                   0
  forward_kinematics(model, data, q);
  subtree_ends(model, data.subtree_end);
  const std::vector<int>& end = data.subtree_end;
  const std::size_t n = model.dof();
  for (std::size_t k = 0; k < n; ++k) {
    const Mat6 x_inv = data.base_to_link[k].inverse().motion_matrix();
    data.world_inertia[k] = x_inv.transpose() * model.links[k].inertia.matrix() * x_inv;
  }
  for (std::size_t k = n; k-- > 0;) {  // now composite
    const int p = model.parent(k);
    if (p >= 0) data.world_inertia[static_cast<std::size_t>(p)] += data.world_inertia[k];
  }
  const auto& s = data.world_motion;
  const auto& ic = data.world_inertia;
  for (std::size_t m = 0; m < n; ++m) {
    Eigen::MatrixXd& d = data.dM[m];
    d.setZero();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i; j < n; ++j) {
        if (!supports(end, i, j)) continue;
        double value = 0.0;
        if (supports(end, i, m) && supports(end, m, j)) {
          value = cross_motion(s[i], s[m]).dot(ic[j] * s[j]);
        } else if (m != j && supports(end, j, m)) {
          value = cross_motion(s[i], s[m]).dot(ic[m] * s[j]) + s[i].dot(ic[m] * cross_motion(s[j], s[m]));
        }
        const auto ii = static_cast<Eigen::Index>(i);
        const auto jj = static_cast<Eigen::Index>(j);
        d(ii, jj) = d(jj, ii) = value;
      }
    }
  }
}

const Eigen::MatrixXd& coriolis_tensor_matrix(const Model& model, Data& data, const VectorRef& q) {
  inertia_matrix_derivatives(model, data, q);
  const auto n = static_cast<Eigen::Index>(model.dof());
  // Christoffel symbols (Section 3.1): v_ijk = 1/2 (dm_kj/dq_i + dm_ki/dq_j - dm_ij/dq_k); V_kj = sum_i v_ijk
  // qd_i. Property 6.3 arranges them as V_m(k, i n + j) = v_ijk so that V(qd, q) x = V_m [qd x].
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        data.Vm(k, i * n + j) =
            0.5 * (data.dM[static_cast<std::size_t>(i)](k, j) + data.dM[static_cast<std::size_t>(j)](k, i) -
                   data.dM[static_cast<std::size_t>(k)](i, j));
      }
    }
  }
  return data.Vm;
}

const Eigen::MatrixXd& coriolis_matrix(const Model& model, Data& data, const VectorRef& q,
                                       const VectorRef& qd) {
  detail::check_size(model, qd, "qd");
  coriolis_tensor_matrix(model, data, q);
  const auto n = static_cast<Eigen::Index>(model.dof());
  data.V.setZero();
  for (Eigen::Index i = 0; i < n; ++i) data.V.noalias() += qd(i) * data.Vm.middleCols(i * n, n);
  return data.V;
}

Eigen::VectorXd kronecker(const VectorRef& a, const VectorRef& b) {
  Eigen::VectorXd r(a.size() * b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) r.segment(i * b.size(), b.size()) = a(i) * b;
  return r;
}

}  // namespace ntvarm
