#include "ntvarm/dynamics/data.hpp"

namespace ntvarm {

Data::Data(const Model& model) {
  const auto n = model.dof();
  const auto ni = static_cast<Eigen::Index>(n);
  parent_to_link.resize(n);
  base_to_link.resize(n);
  joint_motion.assign(n, Vec6::Zero());
  velocity.assign(n, Vec6::Zero());
  acceleration.assign(n, Vec6::Zero());
  force.assign(n, Vec6::Zero());
  angular_velocity.assign(n, Vec3::Zero());
  angular_acceleration.assign(n, Vec3::Zero());
  origin_acceleration.assign(n, Vec3::Zero());
  origin_velocity.assign(n, Vec3::Zero());
  composite_mass.assign(n, 0.0);
  composite_first_moment.assign(n, Vec3::Zero());
  composite_rotational_inertia.assign(n, Mat3::Zero());
  subtree_ends(model, subtree_end);
  joint_sin = Eigen::VectorXd::Zero(ni);
  joint_cos = Eigen::VectorXd::Ones(ni);
  axis_scratch = Eigen::MatrixXd::Zero(ni, 12);
  row_coefficients = Eigen::MatrixXd::Zero(80, ni);
  tree_axes = Eigen::MatrixXd::Zero(ni, 12 * ni);
  tau = Eigen::VectorXd::Zero(ni);
  M = Eigen::MatrixXd::Zero(ni, ni);
  G = Eigen::VectorXd::Zero(ni);
  V = Eigen::MatrixXd::Zero(ni, ni);
  Vm = Eigen::MatrixXd::Zero(ni, ni * ni);
  dM.assign(n, Eigen::MatrixXd::Zero(ni, ni));
  Y = Eigen::MatrixXd::Zero(ni, 10 * ni);
  Y_momentum = Eigen::MatrixXd::Zero(ni, 10 * ni);
  Y_remainder = Eigen::MatrixXd::Zero(ni, 10 * ni);
  world_motion.assign(n, Vec6::Zero());
  world_inertia.assign(n, Mat6::Zero());
  reference_velocity.assign(n, Vec6::Zero());
  jacobian = Eigen::MatrixXd::Zero(6, ni);
  scratch_n = Eigen::VectorXd::Zero(ni);
  qdd = Eigen::VectorXd::Zero(ni);
  llt = Eigen::LLT<Eigen::MatrixXd>(ni);
}

}  // namespace ntvarm
