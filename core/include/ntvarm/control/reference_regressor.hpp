// The regressor of the passivity form of the dynamics (4.16):
//   Y(q, q', v_r, a_r) p = M(q) a_r + V(q', q) v_r + G(q),
// with V the skew-consistent (Christoffel) factorization, so that Y p equals passivity_rnea() for every
// parameter vector p (ordered as inertial_parameters()). With v_r = q' and a_r = q'' it is regressor().
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm {

class ReferenceRegressor {
 public:
  explicit ReferenceRegressor(const Model& model);

  /// n x 10n; throws std::invalid_argument on wrong sizes. Uses `data` for the kinematics only.
  const Eigen::MatrixXd& compute(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                                 const VectorRef& v_r, const VectorRef& a_r);

 private:
  std::vector<Vec6> velocity_, reference_velocity_, acceleration_;
  std::vector<Eigen::Matrix<double, 6, 10>> body_;
  Eigen::MatrixXd y_;
};

}  // namespace ntvarm
