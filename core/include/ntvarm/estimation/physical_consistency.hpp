// Projection of estimated inertial parameters onto the physically consistent set (beyond the thesis: an
// online estimator fed by noisy or poorly exciting data may wander to a negative mass or an inertia that no
// body has, and a controller built on it then has an indefinite inertia matrix).
//
// Full 10-parameter link: the pseudo-inertia J = [[S, h], [h^T, m]] with S = tr(I)/2 * 1 - I (I about the
// link-frame origin, h = m c) is positive semidefinite exactly when the parameters belong to some physical
// mass distribution (positive mass, positive-semidefinite inertia about the centre of mass, triangle
// inequalities); Wensing, Kim & Slotine, RA-L 2017. The map theta <-> J is linear and one-to-one onto the
// symmetric 4 x 4 matrices, so clamping J's eigenvalues at a floor is the exact nearest consistent point in
// the Frobenius norm of J.
//
// Planar link [Izz, m, mcx, mcy]: consistency is m > 0 and Izz >= (mcx^2 + mcy^2) / m (inertia about the
// centre of mass non-negative), i.e. the Hermitian 2 x 2 matrix [[Izz, h], [conj(h), m]] with h = mcx + i mcy
// is positive semidefinite. The real 4-vector and these matrices are in one-to-one linear correspondence, so
// the same eigenvalue clamp is the exact nearest consistent point in the norm Izz^2 + m^2 + 2 |h|^2.
//
// The eigenvalue floor (same unit for kg and kg m^2; default 1e-9) makes the mass strictly positive. The
// thesis's point-mass arm lies on the boundary (zero inertia about the centre of mass), so a floor moves the
// true parameters by at most the floor itself.
#pragma once

#include <Eigen/Core>

#include "ntvarm/estimation/parameter_selection.hpp"

namespace ntvarm {

class PhysicalConsistencyProjection {
 public:
  /// Every link of `selection` must have either all 10 of its columns selected, or exactly the planar four
  /// {Izz, m, mcx, mcy} (in any order), or none; otherwise std::invalid_argument names the link.
  explicit PhysicalConsistencyProjection(const ParameterSelection& selection, double eigenvalue_floor = 1e-9);

  /// Nearest consistent parameters (see above) of a reduced vector in the selection's order.
  Eigen::VectorXd project(const Eigen::Ref<const Eigen::VectorXd>& reduced) const;
  /// Smallest eigenvalue over the links' (pseudo-)inertia matrices: >= 0 for consistent parameters.
  double consistency_margin(const Eigen::Ref<const Eigen::VectorXd>& reduced) const;
  bool is_consistent(const Eigen::Ref<const Eigen::VectorXd>& reduced) const;

  Eigen::Index size() const { return size_; }
  double eigenvalue_floor() const { return floor_; }

 private:
  struct Block {
    bool planar = false;
    // Positions in the reduced vector of, for a planar block, [Izz, m, mcx, mcy]; for a full block the 10
    // parameters in regressor order.
    std::vector<Eigen::Index> positions;
  };
  std::vector<Block> blocks_;
  Eigen::Index size_ = 0;
  double floor_ = 0.0;
};

}  // namespace ntvarm
