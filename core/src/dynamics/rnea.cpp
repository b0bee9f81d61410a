#include "joint_step.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"
#include "x_turn_chain.hpp"

namespace ntvarm {

namespace {

Vec6 base_acceleration(const Model& model) {
  // Gravity enters as a fictitious upward acceleration of the base (Section 3.2.2).
  Vec6 a = Vec6::Zero();
  a.tail<3>() = -model.gravity;
  return a;
}

// Newton-Euler (3.6-3.15) in the link frames with 3-vectors; see detail::link_accelerations for the form.
// kMoving = false is the static case qd = qdd = 0 (gravity_torque).
template <bool kMoving>
void newton_euler(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                  const VectorRef& qdd) {
  const std::size_t n = model.dof();
  detail::joint_sin_cos(model, data, q);
  if (detail::x_turn_chain(model)) {
    detail::x_turn_link_accelerations<kMoving>(model, data, qd.data(), qdd.data(),
                                               detail::StoreLinkMotion{data});
    detail::x_turn_forces<kMoving>(model, data);
    return;
  }
  detail::link_accelerations<kMoving>(model, data, q, qd, qdd);
  // Force and moment about the link origin that keep each link on its motion (3.10-3.12):
  //   F = m (a + dw x c + w x (w x c)),  N = Ic dw + w x (Ic w) + c x F.
  for (std::size_t i = 0; i < n; ++i) {
    const RigidBodyInertia& in = model.links[i].inertia;
    const Vec3& a = data.origin_acceleration[i];
    Vec6& f = data.force[i];
    if (kMoving) {
      const Vec3& w = data.angular_velocity[i];
      const Vec3& dw = data.angular_acceleration[i];
      const Vec3 force = in.mass * (a + dw.cross(in.com) + w.cross(w.cross(in.com)));
      f.tail<3>() = force;
      f.head<3>() = in.inertia_com * dw + w.cross(in.inertia_com * w) + in.com.cross(force);
    } else {
      const Vec3 force = in.mass * a;
      f.tail<3>() = force;
      f.head<3>() = in.com.cross(force);
    }
  }
  // Backward: each joint carries its link's force plus what the children's joints transmit (3.13-3.14),
  // and tau_i = S_i^T f_i. Children come after their parent, so a reverse sweep finishes each subtree first.
  for (std::size_t k = n; k-- > 0;) {
    const Link& link = model.links[k];
    data.tau(static_cast<Eigen::Index>(k)) =
        detail::project_force(link, detail::joint_kind(link), data.force[k]);
    const int p = model.parent(k);
    if (p >= 0) {
      detail::add_force_to_parent(data.parent_to_link[k], data.force[k],
                                  data.force[static_cast<std::size_t>(p)]);
    }
  }
}

void backward_pass(const Model& model, Data& data) {
  for (std::size_t k = model.dof(); k-- > 0;) {
    data.tau(static_cast<Eigen::Index>(k)) = data.joint_motion[k].dot(data.force[k]);
    const int p = model.parent(k);
    if (p >= 0)
      data.force[static_cast<std::size_t>(p)] +=
          data.parent_to_link[k].act_force(data.force[k]);  // (3.13-3.14)
  }
}

}  // namespace

const Eigen::VectorXd& rnea(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                            const VectorRef& qdd) {
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  newton_euler<true>(model, data, q, qd, qdd);
  return data.tau;
}

const Eigen::VectorXd& passivity_rnea(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                                      const VectorRef& v_r, const VectorRef& a_r) {
  detail::check_size(model, qd, "qd");
  detail::check_size(model, v_r, "v_r");
  detail::check_size(model, a_r, "a_r");
  detail::joint_placements(model, data, q);
  const Vec6 a0 = base_acceleration(model);
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Placement& x = data.parent_to_link[i];
    const Vec6& s = data.joint_motion[i];
    const int p = model.parent(i);
    const auto pp = static_cast<std::size_t>(p);
    data.velocity[i] = (p < 0 ? Vec6::Zero() : x.act_inv_motion(data.velocity[pp])) + s * qd(ii);
    data.reference_velocity[i] =
        (p < 0 ? Vec6::Zero() : x.act_inv_motion(data.reference_velocity[pp])) + s * v_r(ii);
    data.acceleration[i] = x.act_inv_motion(p < 0 ? a0 : data.acceleration[pp]) + s * a_r(ii) +
                           cross_motion(data.velocity[i], s * v_r(ii));
    // Body-level Christoffel-consistent factorization B(I, v) v_r =
    // 1/2 [v x* (I v_r) + v_r x* (I v) - I (v x v_r)] (Echeandia and Wensing, 2021), which reduces to
    // v x* I v when v_r = v and makes the assembled V satisfy the skew property (6.8).
    const RigidBodyInertia& inertia = model.links[i].inertia;
    const Vec6& v = data.velocity[i];
    const Vec6& vr = data.reference_velocity[i];
    data.force[i] = inertia.apply(data.acceleration[i]) +
                    0.5 * (cross_force(v, inertia.apply(vr)) + cross_force(vr, inertia.apply(v)) -
                           inertia.apply(cross_motion(v, vr)));
  }
  backward_pass(model, data);
  return data.tau;
}

const Eigen::VectorXd& gravity_torque(const Model& model, Data& data, const VectorRef& q) {
  detail::check_size(model, q, "q");
  newton_euler<false>(model, data, q, q, q);
  data.G = data.tau;
  return data.G;
}

const Eigen::VectorXd& forward_dynamics(const Model& model, Data& data, const VectorRef& q,
                                        const VectorRef& qd, const VectorRef& tau) {
  detail::check_size(model, tau, "tau");
  data.scratch_n.setZero();
  rnea(model, data, q, qd, data.scratch_n);
  data.qdd = tau - data.tau;
  inertia_matrix(model, data, q);
  data.llt.compute(data.M);
  data.llt.solveInPlace(data.qdd);
  return data.qdd;
}

double kinetic_energy(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd) {
  detail::check_size(model, qd, "qd");
  inertia_matrix(model, data, q);
  data.scratch_n.noalias() = data.M * qd;
  return 0.5 * qd.dot(data.scratch_n);
}

double potential_energy(const Model& model, Data& data, const VectorRef& q) {
  forward_kinematics(model, data, q);
  double energy = 0.0;
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const RigidBodyInertia& in = model.links[i].inertia;
    energy -= in.mass * model.gravity.dot(data.base_to_link[i].act_point(in.com));
  }
  return energy;
}

}  // namespace ntvarm
