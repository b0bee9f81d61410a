#include "ntvarm/sim/principal_inertia.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace ntvarm::sim {

PrincipalInertia principal_inertia(const Mat3& inertia) {
  if (!inertia.allFinite()) throw std::invalid_argument("principal_inertia: inertia is not finite");
  if ((inertia - inertia.transpose()).norm() > 1e-12 * (1.0 + inertia.norm())) {
    throw std::invalid_argument("principal_inertia: inertia is not symmetric");
  }
  PrincipalInertia result;
  const bool diagonal = inertia(0, 1) == 0.0 && inertia(0, 2) == 0.0 && inertia(1, 2) == 0.0;
  if (diagonal) {
    result.moments = inertia.diagonal();
    return result;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
  result.axes = eig.eigenvectors();
  // An eigenvector basis may be a reflection; flipping one axis keeps the same diagonal and makes it a
  // rotation.
  if (result.axes.determinant() < 0.0) result.axes.col(2) = -result.axes.col(2);
  result.moments = eig.eigenvalues();
  return result;
}

}  // namespace ntvarm::sim
