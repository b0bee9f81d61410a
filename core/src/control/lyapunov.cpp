#include "ntvarm/control/lyapunov.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>
#include <string>

namespace ntvarm {

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || q.rows() != n || q.cols() != n || n == 0) {
    throw std::invalid_argument("solve_lyapunov: A and Q must be square of the same size");
  }
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd kron(n * n, n * n);
  // vec(A^T P) = (I (x) A^T) vec(P), vec(P A) = (A^T (x) I) vec(P) (column-major vec).
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      kron.block(i * n, j * n, n, n) = identity(i, j) * a.transpose() + a(j, i) * identity;
    }
  }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(q.data(), n * n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(kron);
  if (!lu.isInvertible()) throw std::invalid_argument("solve_lyapunov: A has eigenvalues summing to zero");
  const Eigen::VectorXd x = lu.solve(rhs);
  Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  p = 0.5 * (p + p.transpose()).eval();
  if (Eigen::LLT<Eigen::MatrixXd>(p).info() != Eigen::Success) {
    throw std::invalid_argument("solve_lyapunov: solution is not positive definite (is A Hurwitz?)");
  }
  return p;
}

Eigen::MatrixXd second_order_error_matrix(const Eigen::VectorXd& kv, const Eigen::VectorXd& kp) {
  if (kv.size() != kp.size()) throw std::invalid_argument("second_order_error_matrix: gain sizes differ");
  const Eigen::Index n = kv.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topLeftCorner(n, n) = -kv.asDiagonal().toDenseMatrix();
  a.topRightCorner(n, n) = -kp.asDiagonal().toDenseMatrix();
  a.bottomLeftCorner(n, n).setIdentity();
  return a;
}

}  // namespace ntvarm
