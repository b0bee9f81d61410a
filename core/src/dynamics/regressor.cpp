#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

using BodyRegressor = Eigen::Matrix<double, 6, 10>;

BodyRegressor cross_force_columns(const Vec6& v, const BodyRegressor& y) {
  BodyRegressor r;
  for (int c = 0; c < 10; ++c) r.col(c) = cross_force(v, y.col(c));
  return r;
}

// Velocities of every link for joint velocities qd (and the spatial acceleration with gravity when qdd
// given).
void velocities(const Model& model, Data& data, const VectorRef& qd) {
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Vec6 v_parent = i == 0 ? Vec6::Zero() : data.parent_to_link[i].act_inv_motion(data.velocity[i - 1]);
    data.velocity[i] = v_parent + data.joint_motion[i] * qd(static_cast<Eigen::Index>(i));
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
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  detail::joint_placements(model, data, q);
  const std::size_t n = model.dof();
  Vec6 a0 = Vec6::Zero();
  a0.tail<3>() = -model.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Placement& x = data.parent_to_link[i];
    const Vec6& s = data.joint_motion[i];
    data.velocity[i] = (i == 0 ? Vec6::Zero() : x.act_inv_motion(data.velocity[i - 1])) + s * qd(ii);
    data.acceleration[i] = (i == 0 ? x.act_inv_motion(a0) : x.act_inv_motion(data.acceleration[i - 1])) +
                           s * qdd(ii) + cross_motion(data.velocity[i], s * qd(ii));
    data.body_regressor[i] = body_regressor(data.acceleration[i]) +
                             cross_force_columns(data.velocity[i], body_regressor(data.velocity[i]));
  }
  // Y(j, block k) = S_j^T X*_(j<-k) Yb_k = (X_(k<-j) S_j)^T Yb_k: carry the joint axis outwards instead of
  // carrying ten force columns inwards.
  data.Y.setZero();
  for (std::size_t j = 0; j < n; ++j) {
    Vec6 axis = data.joint_motion[j];
    for (std::size_t k = j; k < n; ++k) {
      if (k > j) axis = data.parent_to_link[k].act_inv_motion(axis);
      data.Y.block<1, 10>(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(10 * k)) =
          axis.transpose() * data.body_regressor[k];
    }
  }
  return data.Y;
}

void momentum_regressors(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd) {
  // p_i = S_i^T H_i with H_i the spatial momentum of links i..n-1 in frame i, and
  // b_i = dK/dq_i - G_i = -S_i^T (v_i x* H_i) - S_i^T (gravity force of links i..n-1); both linear in the
  // parameters through the body regressor, so that tau = d/dt p - b (7.32).
  detail::check_size(model, qd, "qd");
  forward_kinematics(model, data, q);
  velocities(model, data, qd);
  const std::size_t n = model.dof();
  Vec6 minus_g = Vec6::Zero();
  minus_g.tail<3>() = -model.gravity;
  for (std::size_t k = 0; k < n; ++k) {
    data.body_regressor[k] = body_regressor(data.velocity[k]);
    data.body_regressor_aux[k] = body_regressor(data.base_to_link[k].act_inv_motion(minus_g));
  }
  // As in regressor(): with s_k = X_(k<-j) S_j and u_k = X_(k<-j) (v_j x S_j),
  //   Y_momentum(j, k) = s_k^T Yb(v_k),  Y_remainder(j, k) = u_k^T Yb(v_k) - s_k^T Yb(-g_k),
  // using -S^T (v x* F) = (v x S)^T F.
  data.Y_momentum.setZero();
  data.Y_remainder.setZero();
  for (std::size_t j = 0; j < n; ++j) {
    Vec6 axis = data.joint_motion[j];
    Vec6 axis_rate = cross_motion(data.velocity[j], axis);
    const auto jj = static_cast<Eigen::Index>(j);
    for (std::size_t k = j; k < n; ++k) {
      if (k > j) {
        axis = data.parent_to_link[k].act_inv_motion(axis);
        axis_rate = data.parent_to_link[k].act_inv_motion(axis_rate);
      }
      const auto block = static_cast<Eigen::Index>(10 * k);
      data.Y_momentum.block<1, 10>(jj, block) = axis.transpose() * data.body_regressor[k];
      data.Y_remainder.block<1, 10>(jj, block) =
          axis_rate.transpose() * data.body_regressor[k] - axis.transpose() * data.body_regressor_aux[k];
    }
  }
}

}  // namespace ntvarm
