// Reduced models: a tree with some joints frozen (Pinocchio's buildReducedModel) and the serial chain between
// two links of a tree (KDL's Tree::getChain, keeping the other bodies' mass).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct ReducedModel {
  Model model;
  /// full_joint[i]: the joint of the full model that joint i of the reduced one is.
  std::vector<std::size_t> full_joint;
};

/// The model with the given joints (indices into model.links) held at the given positions: each frozen
/// link is welded to its parent at that position (its mass properties added to the parent's, or dropped
/// when the parent is the fixed base), and its children hang from the parent through the frozen placement.
/// Links keep their depth-first order. Throws std::invalid_argument for an index out of range, a joint
/// named twice, a non-finite position, or when every joint is frozen.
ReducedModel lock_joints(const Model& model, const std::vector<std::pair<std::size_t, double>>& locked);

/// The joints on the path from `base` (a link index, or kBaseParent for the fixed base) to `tip`, both
/// exclusive of base's own joint: base must support tip. The bodies off that path keep their mass, frozen
/// at the positions in `held` (0 for a joint not listed there), as do the links above base.
ReducedModel extract_chain(const Model& model, int base, std::size_t tip,
                           const std::vector<std::pair<std::size_t, double>>& held);

}  // namespace ntvarm
