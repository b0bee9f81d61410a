// The acceleration-free split of the dynamics (7.32) in pieces, so that the filtered regressor can take
// only what it needs from one forward pass: the link velocities, the regressor column blocks of the links
// whose parameters are unknown, and the known links' share in O(n) without forming their blocks.
#pragma once

#include <cstddef>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm::detail {

/// Per link i, in its frame: data.angular_velocity[i] = w_i, data.origin_velocity[i] = v_i (the frame
/// origin's), data.origin_acceleration[i] = the gravity vector g_i, and data.parent_to_link[i] at q.
/// q, qd: n (sizes are the caller's to check).
void link_velocities(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd);

/// Column blocks k of Y_momentum and Y_remainder (momentum_regressors) at joint velocities qd (n, those
/// given to link_velocities) for the `count` links in `links`
/// (ascending, distinct; nullptr = every link, count ignored), each an n x 10 column-major block: the i-th
/// at yp + 10 i n and yb + 10 i n. Rows j > k, zero, are not written: the caller zeroes the outputs once
/// (a single fill costs less than many short ones). Needs link_velocities.
void momentum_regressor_blocks(const Model& model, Data& data, const double* qd, const int* links,
                               std::size_t count, double* yp, double* yb);

/// p = Y_momentum zeta = M(q) qd and b = Y_remainder zeta = dK/dq - G(q) (both n) for the parameters zeta
/// (10 n, inertial_parameters() order) in O(n), without forming the regressors:
///   H_j = sum over the subtree of j of X*_(j<-k) I_k v_k,   F_j = sum of X*_(j<-k) I_k [0; -g_k],
///   p_j = S_j^T H_j,   b_j = (v_j x S_j)^T H_j - S_j^T F_j
/// (the sums of momentum_regressors' row j over the blocks k, weighted by zeta_k). Needs link_velocities.
/// Scratch: data.force holds H_j and data.acceleration F_j (both spatial forces in link j frame).
void momentum_and_remainder(const Model& model, Data& data, const double* zeta, double* p, double* b);

}  // namespace ntvarm::detail
