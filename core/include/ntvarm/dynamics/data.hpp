// Scratch workspace for the dynamics algorithms (Pinocchio's Model/Data split): sized once from a Model,
// then reused so that no algorithm allocates per call. A Data is not shared between threads.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct Data {
  explicit Data(const Model& model);

  // Kinematics, per link (index i is link i).
  std::vector<Placement> parent_to_link;  // link i frame in link i-1 frame (base for i = 0), at current q
  std::vector<Placement> base_to_link;    // link i frame in the base frame
  std::vector<Vec6> joint_motion;         // motion subspace S_i of joint i, in link i frame
  std::vector<Vec6> velocity;             // spatial velocity of link i, in link i frame (passivity_rnea)
  std::vector<Vec6> acceleration;         // spatial acceleration (passivity_rnea; gravity included)
  std::vector<Vec6> force;                // spatial force transmitted by joint i, in link i frame

  // Newton-Euler forward pass in 3-vectors (rnea, gravity_torque, regressor), link i frame: angular
  // velocity, angular acceleration, and the acceleration of the frame origin with gravity as an upward
  // acceleration of the base.
  std::vector<Vec3> angular_velocity;
  std::vector<Vec3> angular_acceleration;
  std::vector<Vec3> origin_acceleration;  // (momentum_regressors: gravity in link i frame)
  std::vector<Vec3> origin_velocity;      // momentum_regressors: linear velocity of the frame origin

  // CRBA composite bodies (links i..n-1) in link i frame, as inertial parameters about the frame origin:
  // mass, first moment m c and rotational inertia (the regressor's parametrization, which adds linearly).
  std::vector<double> composite_mass;
  std::vector<Vec3> composite_first_moment;
  std::vector<Mat3> composite_rotational_inertia;

  // Results.
  Eigen::VectorXd tau;              // rnea
  Eigen::MatrixXd M;                // inertia_matrix (full symmetric)
  Eigen::VectorXd G;                // gravity_torque
  Eigen::MatrixXd V;                // coriolis_matrix (Christoffel form)
  Eigen::MatrixXd Vm;               // coriolis_tensor_matrix, n x n^2
  std::vector<Eigen::MatrixXd> dM;  // dM/dq_k, k = 0..n-1
  Eigen::MatrixXd Y;                // regressor, n x 10n
  Eigen::MatrixXd Y_momentum;       // momentum regressor: Y_momentum * params = M(q) qd
  Eigen::MatrixXd Y_remainder;      // remainder regressor: Y_remainder * params = dK/dq - G(q)

  Eigen::VectorXd qdd;  // forward_dynamics

  // Internal scratch.
  std::vector<int> subtree_end;          // subtree_ends() of the model (CRBA, dM, regressors)
  Eigen::MatrixXd tree_axes;             // n x 12n: per link, its ancestors' axes in its frame (regressors)
  Eigen::VectorXd joint_sin, joint_cos;  // sin q_i, cos q_i of the last call
  Eigen::MatrixXd axis_scratch;  // n x 12: joint axes (regressors) or forces (CRBA) as arrays over links
  // 80 x n: per link, the coefficients of its regressor rows on x-turn chains, read as pairs of doubles
  // (Eigen aligns the storage to 16 bytes).
  Eigen::MatrixXd row_coefficients;
  std::vector<Vec6> reference_velocity;
  Eigen::LLT<Eigen::MatrixXd> llt;
  std::vector<Vec6> world_motion;   // S_i in the base frame
  std::vector<Mat6> world_inertia;  // link inertia in the base frame
  Eigen::MatrixXd jacobian;         // 6 x n scratch
  Eigen::VectorXd scratch_n;
};

}  // namespace ntvarm
