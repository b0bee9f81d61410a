// Which columns of a filtered regressor (10 per unknown link, in inertial_parameters() order
// [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], inertia about the link-frame origin) an estimator solves
// for.
//
// A planar arm whose joint axes are all parallel to z excites only [Izz, m, mcx, mcy] of a link (the thesis's
// zeta = [T~zz, m, m cx, m cy] of Section 7.5; T~zz is the inertia about the joint axis, i.e. Izz about the
// link-frame origin). Solving for the other six would leave them unexcited forever, so the planar selection
// drops them and the estimator works on 4 parameters per link.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ntvarm {

class ParameterSelection {
 public:
  /// Every parameter of `links` unknown links (10 per link, regressor order).
  static ParameterSelection all(int links);
  /// Per link [Izz, m, mcx, mcy] (the thesis's zeta order), columns {10k+9, 10k, 10k+1, 10k+2}.
  static ParameterSelection planar(int links);
  /// Explicit columns of a regressor with 10 * links columns; throws std::invalid_argument for an empty list,
  /// an index out of range or a repeated index.
  static ParameterSelection from_columns(std::vector<int> columns, int links);

  /// Number of selected parameters p.
  Eigen::Index size() const { return static_cast<Eigen::Index>(columns_.size()); }
  /// Number of columns of the full regressor (10 * links).
  Eigen::Index full_size() const { return 10 * links_; }
  int links() const { return links_; }
  const std::vector<int>& columns() const { return columns_; }
  /// The complementary columns, in increasing order.
  const std::vector<int>& unselected() const { return unselected_; }

  /// W(:, columns): the n x p regressor the estimator sees. Throws if W does not have full_size() columns.
  Eigen::MatrixXd select_columns(const Eigen::Ref<const Eigen::MatrixXd>& full_regressor) const;
  /// theta(columns) of a full_size() vector.
  Eigen::VectorXd select(const Eigen::Ref<const Eigen::VectorXd>& full) const;
  /// `full` with its selected entries replaced by `reduced`.
  Eigen::VectorXd insert(const Eigen::Ref<const Eigen::VectorXd>& reduced, Eigen::VectorXd full) const;
  /// W(:, unselected) * full(unselected): what the unselected parameters (held at `full`) contribute.
  Eigen::VectorXd unselected_contribution(const Eigen::Ref<const Eigen::MatrixXd>& full_regressor,
                                          const Eigen::Ref<const Eigen::VectorXd>& full) const;

 private:
  ParameterSelection(std::vector<int> columns, int links);
  std::vector<int> columns_;
  std::vector<int> unselected_;
  int links_ = 0;
};

}  // namespace ntvarm
