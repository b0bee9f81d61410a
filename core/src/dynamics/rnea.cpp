#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace {

Vec6 base_acceleration(const Model& model) {
  // Gravity enters as a fictitious upward acceleration of the base (Section 3.2.2).
  Vec6 a = Vec6::Zero();
  a.tail<3>() = -model.gravity;
  return a;
}

void backward_pass(const Model& model, Data& data) {
  for (std::size_t k = model.dof(); k-- > 0;) {
    data.tau(static_cast<Eigen::Index>(k)) = data.joint_motion[k].dot(data.force[k]);
    if (k > 0) data.force[k - 1] += data.parent_to_link[k].act_force(data.force[k]);  // (3.13-3.14)
  }
}

}  // namespace

const Eigen::VectorXd& rnea(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                            const VectorRef& qdd) {
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  detail::joint_placements(model, data, q);
  const Vec6 a0 = base_acceleration(model);
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Placement& x = data.parent_to_link[i];
    const Vec6& s = data.joint_motion[i];
    const Vec6 v_parent = i == 0 ? Vec6::Zero() : x.act_inv_motion(data.velocity[i - 1]);
    const Vec6 a_parent = i == 0 ? x.act_inv_motion(a0) : x.act_inv_motion(data.acceleration[i - 1]);
    data.velocity[i] = v_parent + s * qd(ii);                                                    // (3.7)
    data.acceleration[i] = a_parent + s * qdd(ii) + cross_motion(data.velocity[i], s * qd(ii));  // (3.8-3.9)
    const RigidBodyInertia& inertia = model.links[i].inertia;
    data.force[i] = inertia.apply(data.acceleration[i]) +
                    cross_force(data.velocity[i], inertia.apply(data.velocity[i]));  // (3.10-3.12)
  }
  backward_pass(model, data);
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
    data.velocity[i] = (i == 0 ? Vec6::Zero() : x.act_inv_motion(data.velocity[i - 1])) + s * qd(ii);
    data.reference_velocity[i] =
        (i == 0 ? Vec6::Zero() : x.act_inv_motion(data.reference_velocity[i - 1])) + s * v_r(ii);
    data.acceleration[i] = (i == 0 ? x.act_inv_motion(a0) : x.act_inv_motion(data.acceleration[i - 1])) +
                           s * a_r(ii) + cross_motion(data.velocity[i], s * v_r(ii));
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
  data.scratch_n.setZero();
  rnea(model, data, q, data.scratch_n, data.scratch_n);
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
  return 0.5 * qd.dot(data.M * qd);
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
