#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

// Congruence X^-T I X^-1 that carries a child-frame inertia into the parent frame, for the placement of the
// child in the parent.
Mat6 inertia_to_parent(const Placement& child_in_parent, const Mat6& inertia) {
  const Mat6 x_inv = child_in_parent.inverse().motion_matrix();
  return x_inv.transpose() * inertia * x_inv;
}

}  // namespace

const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& data, const VectorRef& q) {
  detail::joint_placements(model, data, q);
  const std::size_t n = model.dof();
  for (std::size_t i = 0; i < n; ++i) data.composite_inertia[i] = model.links[i].inertia.matrix();
  for (std::size_t i = n; i-- > 1;) {
    data.composite_inertia[i - 1] += inertia_to_parent(data.parent_to_link[i], data.composite_inertia[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Vec6 f = data.composite_inertia[i] * data.joint_motion[i];
    const auto ii = static_cast<Eigen::Index>(i);
    data.M(ii, ii) = data.joint_motion[i].dot(f);
    for (std::size_t j = i; j-- > 0;) {
      f = data.parent_to_link[j + 1].act_force(f);
      const auto jj = static_cast<Eigen::Index>(j);
      data.M(ii, jj) = data.M(jj, ii) = data.joint_motion[j].dot(f);
    }
  }
  return data.M;
}

const Eigen::MatrixXd& inertia_matrix_jacobian_sum(const Model& model, Data& data, const VectorRef& q) {
  // M = sum_k J_ck^T diag(m_k I, T_k) J_ck with the centre-of-mass Jacobian of (3.1 / 7.16), all in the base
  // frame; independent of the spatial-algebra recursions above.
  forward_kinematics(model, data, q);
  const std::size_t n = model.dof();
  data.M.setZero();
  for (std::size_t k = 0; k < n; ++k) {
    const RigidBodyInertia& in = model.links[k].inertia;
    const Vec3 com = data.base_to_link[k].act_point(in.com);
    const Mat3 r = data.base_to_link[k].rotation;
    const Mat3 inertia_world = r * in.inertia_com * r.transpose();
    data.jacobian.setZero();
    for (std::size_t j = 0; j <= k; ++j) {
      const Vec3 z = data.base_to_link[j].rotation * model.links[j].axis;
      const auto jj = static_cast<Eigen::Index>(j);
      if (model.links[j].joint_type == JointType::Revolute) {
        data.jacobian.block<3, 1>(0, jj) = z.cross(com - data.base_to_link[j].translation);
        data.jacobian.block<3, 1>(3, jj) = z;
      } else {
        data.jacobian.block<3, 1>(0, jj) = z;
      }
    }
    const auto lin = data.jacobian.topRows<3>();
    const auto ang = data.jacobian.bottomRows<3>();
    data.M.noalias() += in.mass * lin.transpose() * lin;
    data.M.noalias() += ang.transpose() * inertia_world * ang;
  }
  return data.M;
}

void inertia_matrix_derivatives(const Model& model, Data& data, const VectorRef& q) {
  // With M_ij = S_i^T Ic_max(i,j) S_j in the base frame (Ic_k: composite inertia of links k..n-1),
  // dS_j/dq_m = S_m x S_j and dI_l/dq_m = S_m x* I_l - I_l S_m x for m <= l. For i <= j this gives
  //   m <  i:      0
  //   i <= m <= j: (S_i x S_m)^T Ic_j S_j
  //   m >  j:      (S_i x S_m)^T Ic_m S_j + S_i^T Ic_m (S_j x S_m)
  forward_kinematics(model, data, q);
  const std::size_t n = model.dof();
  for (std::size_t k = 0; k < n; ++k) {
    const Mat6 x_inv = data.base_to_link[k].inverse().motion_matrix();
    data.world_inertia[k] = x_inv.transpose() * model.links[k].inertia.matrix() * x_inv;
  }
  for (std::size_t k = n; k-- > 1;) data.world_inertia[k - 1] += data.world_inertia[k];  // now composite
  const auto& s = data.world_motion;
  const auto& ic = data.world_inertia;
  for (std::size_t m = 0; m < n; ++m) {
    Eigen::MatrixXd& d = data.dM[m];
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i; j < n; ++j) {
        double value = 0.0;
        if (m >= i && m <= j) {
          value = cross_motion(s[i], s[m]).dot(ic[j] * s[j]);
        } else if (m > j) {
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
