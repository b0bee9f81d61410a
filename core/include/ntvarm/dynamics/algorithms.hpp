// Rigid-body dynamics of a serial chain as free functions over a constant Model and a scratch Data.
// Equation numbers refer to the thesis (shared/thesis/thesis.md). None of these allocate.
//
// All functions check the sizes of q, qd, qdd against the model and throw std::invalid_argument otherwise.
#pragma once

#include <Eigen/Core>

#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

/// Link placements for configuration q (fills data.parent_to_link, data.base_to_link, data.joint_motion).
void forward_kinematics(const Model& model, Data& data, const VectorRef& q);

/// Recursive Newton-Euler inverse dynamics tau = M q'' + V q' + G (3.6-3.15), gravity included.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                            const VectorRef& qdd);

/// The same recursion with a separate velocity for the Coriolis term:
/// returns M(q) a_r + V(qd, q) v_r + G(q) with V the Christoffel (skew-consistent) matrix, in O(n).
/// This is what Slotine-Li (4.16) and the thesis's (6.14) need without forming matrices.
const Eigen::VectorXd& passivity_rnea(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                                      const VectorRef& v_r, const VectorRef& a_r);

/// Inertia matrix M(q) by the composite-rigid-body algorithm.
const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& data, const VectorRef& q);

/// Inertia matrix as the Jacobian sum M = sum_i J_ci^T Q_i J_ci (3.1 / 7.20); a cross-check of CRBA.
const Eigen::MatrixXd& inertia_matrix_jacobian_sum(const Model& model, Data& data, const VectorRef& q);

/// Gravity torque G(q).
const Eigen::VectorXd& gravity_torque(const Model& model, Data& data, const VectorRef& q);

/// Partial derivatives dM/dq_k for every k (stored in data.dM).
void inertia_matrix_derivatives(const Model& model, Data& data, const VectorRef& q);

/// Coriolis/centrifugal matrix V(qd, q) from the Christoffel symbols (Section 3.1), so that
/// M' - 2V is skew-symmetric (3.16 / 6.8).
const Eigen::MatrixXd& coriolis_matrix(const Model& model, Data& data, const VectorRef& q,
                                       const VectorRef& qd);

/// V_m(q), n x n^2, with V(qd, q) x = V_m(q) [qd x] where [qd x]_(j n + k) = qd_j x_k (Property 6.3).
const Eigen::MatrixXd& coriolis_tensor_matrix(const Model& model, Data& data, const VectorRef& q);

/// [a b] of Property 6.3: the Kronecker product a (x) b.
Eigen::VectorXd kronecker(const VectorRef& a, const VectorRef& b);

/// Regressor Y(q, qd, qdd), n x 10n, with Y * inertial_parameters(model) = rnea(q, qd, qdd) (1.2 / 4.15).
const Eigen::MatrixXd& regressor(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                                 const VectorRef& qdd);

/// The acceleration-free split of the dynamics (7.32): tau = d/dt p - b, with the generalized momentum
/// p = M(q) qd (the thesis's A, 7.37) and b = dK/dq - G(q) (its B up to sign, 7.49).
/// Fills data.Y_momentum (Y_momentum * params = p) and data.Y_remainder (Y_remainder * params = b).
void momentum_regressors(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd);

/// Forward dynamics q'' = M(q)^-1 (tau - V(qd, q) qd - G(q)).
const Eigen::VectorXd& forward_dynamics(const Model& model, Data& data, const VectorRef& q,
                                        const VectorRef& qd, const VectorRef& tau);

/// Body regressor: RigidBodyInertia::apply(m) = body_regressor(m) * inertial_parameters(inertia).
Eigen::Matrix<double, 6, 10> body_regressor(const Vec6& m);

/// Kinetic energy 1/2 qd^T M qd and potential energy (zero at the base origin) of the whole chain.
double kinetic_energy(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd);
double potential_energy(const Model& model, Data& data, const VectorRef& q);

}  // namespace ntvarm
