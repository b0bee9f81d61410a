// Principal axes of a rotational inertia: Bullet stores a link's inertia as a diagonal in the link's own
// (centre-of-mass) frame, so a non-diagonal inertia is represented by rotating that frame onto the principal
// axes.
#pragma once

#include "ntvarm/model/spatial.hpp"

namespace ntvarm::sim {

struct PrincipalInertia {
  /// Columns are the principal axes in the original frame; a proper rotation (determinant +1).
  Mat3 axes = Mat3::Identity();
  /// Principal moments, so that inertia = axes * diag(moments) * axes^T.
  Vec3 moments = Vec3::Zero();
};

/// Diagonalizes a symmetric inertia. An inertia that is already diagonal keeps axes = identity exactly, so
/// the usual case adds no round-off. Throws std::invalid_argument for a non-finite or non-symmetric matrix.
PrincipalInertia principal_inertia(const Mat3& inertia);

}  // namespace ntvarm::sim
