#include "ntvarm/control/reference_regressor.hpp"

#include <stdexcept>
#include <string>

namespace ntvarm {

namespace {

using BodyRegressor = Eigen::Matrix<double, 6, 10>;

BodyRegressor cross_force_columns(const Vec6& v, const BodyRegressor& y) {
  BodyRegressor r;
  for (int c = 0; c < 10; ++c) r.col(c) = cross_force(v, y.col(c));
  return r;
}

void check(const Model& model, const VectorRef& v, const char* name) {
  if (v.size() != static_cast<Eigen::Index>(model.dof())) {
    throw std::invalid_argument(std::string("reference regressor: ") + name + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(model.dof()));
  }
}

}  // namespace

ReferenceRegressor::ReferenceRegressor(const Model& model)
    : velocity_(model.dof()),
      reference_velocity_(model.dof()),
      acceleration_(model.dof()),
      body_(model.dof()),
      y_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(model.dof()),
                               kParametersPerLink * static_cast<Eigen::Index>(model.dof()))) {}

const Eigen::MatrixXd& ReferenceRegressor::compute(const Model& model, Data& data, const VectorRef& q,
                                                   const VectorRef& qd, const VectorRef& v_r,
                                                   const VectorRef& a_r) {
  check(model, q, "q");
  check(model, qd, "qd");
  check(model, v_r, "v_r");
  check(model, a_r, "a_r");
  if (velocity_.size() != model.dof())
    throw std::invalid_argument("reference regressor: built for another model");
  forward_kinematics(model, data, q);
  const std::size_t n = model.dof();
  Vec6 a0 = Vec6::Zero();
  a0.tail<3>() = -model.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Placement& x = data.parent_to_link[i];
    const Vec6& s = data.joint_motion[i];
    const int p = model.parent(i);
    const auto pp = static_cast<std::size_t>(p);
    velocity_[i] = (p < 0 ? Vec6::Zero() : x.act_inv_motion(velocity_[pp])) + s * qd(ii);
    reference_velocity_[i] = (p < 0 ? Vec6::Zero() : x.act_inv_motion(reference_velocity_[pp])) + s * v_r(ii);
    acceleration_[i] = x.act_inv_motion(p < 0 ? a0 : acceleration_[pp]) + s * a_r(ii) +
                       cross_motion(velocity_[i], s * v_r(ii));
    // The same body-level factorization as passivity_rnea:
    // f = I a + 1/2 [v x* (I v_r) + v_r x* (I v) - I (v x v_r)], each term linear in the parameters.
    const Vec6& v = velocity_[i];
    const Vec6& vr = reference_velocity_[i];
    body_[i] = body_regressor(acceleration_[i]) +
               0.5 * (cross_force_columns(v, body_regressor(vr)) +
                      cross_force_columns(vr, body_regressor(v)) - body_regressor(cross_motion(v, vr)));
  }
  // Row j, block k: S_j carried out to link k's frame, for every k in j's subtree (zero elsewhere).
  y_.setZero();
  for (std::size_t k = 0; k < n; ++k) {
    const Placement to_k = data.base_to_link[k].inverse();
    for (int j = static_cast<int>(k); j >= 0; j = model.parent(static_cast<std::size_t>(j))) {
      const auto jj = static_cast<std::size_t>(j);
      const Vec6 axis = to_k.act_motion(data.world_motion[jj]);
      y_.block<1, 10>(j, kParametersPerLink * static_cast<Eigen::Index>(k)) = axis.transpose() * body_[k];
    }
  }
  return y_;
}

}  // namespace ntvarm
