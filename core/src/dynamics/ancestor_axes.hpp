// The joint axes of a link's ancestors carried into the link's frame, shared by the regressors (Atkeson, An
// and Hollerbach's form: row j of column block k is (X_(k<-j) S_j)^T times link k's body regressor).
#pragma once

#include <algorithm>

#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::detail {

// Joint axes u_j (j < count), stored as six arrays over j (angular x, y, z, linear x, y, z), carried from
// a link's frame into its child's, placed at (r, t): u <- X^-1 u. A plain loop over j that vectorizes.
inline void axes_to_child(const Mat3& r, const Vec3& t, Eigen::Index count, double* __restrict wx_,
                          double* __restrict wy_, double* __restrict wz_, double* __restrict vx_,
                          double* __restrict vy_, double* __restrict vz_) {
  const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2),
               r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2), tx = t.x(), ty = t.y(), tz = t.z();
  for (Eigen::Index j = 0; j < count; ++j) {
    const double wx = wx_[j], wy = wy_[j], wz = wz_[j];
    const double lx = vx_[j] - (ty * wz - tz * wy);
    const double ly = vy_[j] - (tz * wx - tx * wz);
    const double lz = vz_[j] - (tx * wy - ty * wx);
    wx_[j] = r00 * wx + r10 * wy + r20 * wz;
    wy_[j] = r01 * wx + r11 * wy + r21 * wz;
    wz_[j] = r02 * wx + r12 * wy + r22 * wz;
    vx_[j] = r00 * lx + r10 * ly + r20 * lz;
    vy_[j] = r01 * lx + r11 * ly + r21 * lz;
    vz_[j] = r02 * lx + r12 * ly + r22 * lz;
  }
}

// The joint axes of link k and its ancestors in link k's frame, as `arrays` arrays over the joint index j
// (groups of six: angular x, y, z, linear x, y, z) with zeros for the joints that do not support link k;
// entry k is left for the caller. A chain carries one set of arrays outwards in place. In a tree each link
// starts from a copy of its parent's, which a later sibling needs unchanged.
inline double* ancestor_axes(const Model& model, Data& data, bool chain, std::size_t k, int arrays) {
  const Eigen::Index ld = data.axis_scratch.rows();
  const auto kk = static_cast<Eigen::Index>(k);
  const Placement& x = data.parent_to_link[k];
  if (chain) {
    double* const u = data.axis_scratch.data();
    for (int g = 0; k > 0 && g < arrays; g += 6) {
      double* const a = u + g * ld;
      axes_to_child(x.rotation, x.translation, kk, a, a + ld, a + 2 * ld, a + 3 * ld, a + 4 * ld, a + 5 * ld);
    }
    return u;
  }
  double* const u = data.tree_axes.data() + arrays * ld * kk;
  const int p = model.parent(k);
  const Eigen::Index kept = p + 1;  // entries 0..p: the parent's ancestors (zeros for the others)
  for (int c = 0; c < arrays; ++c) {
    double* const column = u + c * ld;
    if (p >= 0) std::copy_n(data.tree_axes.data() + arrays * ld * p + c * ld, kept, column);
    std::fill(column + kept, column + kk, 0.0);
  }
  for (int g = 0; p >= 0 && g < arrays; g += 6) {
    double* const a = u + g * ld;
    axes_to_child(x.rotation, x.translation, kept, a, a + ld, a + 2 * ld, a + 3 * ld, a + 4 * ld, a + 5 * ld);
  }
  return u;
}

}  // namespace ntvarm::detail
