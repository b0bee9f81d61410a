// The continuous Lyapunov equation, needed by the controllers whose adaptive or switching law is written in
// terms of P with P A + A^T P = -Q (4.11, 5.29).
#pragma once

#include <Eigen/Core>

namespace ntvarm {

/// Solves A^T P + P A = -Q for symmetric P (A Hurwitz, Q symmetric positive definite) by the Kronecker form
/// (I (x) A^T + A^T (x) I) vec(P) = -vec(Q); sizes up to a few tens, as for 2n x 2n error dynamics.
/// Throws std::invalid_argument if the sizes disagree, or if P comes out not positive definite (A not
/// Hurwitz).
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);

/// The 2n x 2n matrix [[-Kv, -Kp], [I, 0]] of the error dynamics eps' = A eps, eps = [e'; e] (4.11, 7.7).
Eigen::MatrixXd second_order_error_matrix(const Eigen::VectorXd& kv, const Eigen::VectorXd& kp);

}  // namespace ntvarm
