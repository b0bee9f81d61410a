#pragma once

#include <stdexcept>
#include <string>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm::detail {

[[noreturn]] inline void throw_size_mismatch(const Model& model, const VectorRef& v, const char* what) {
  throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) + " entries, model '" +
                              model.name + "' has " + std::to_string(model.dof()) + " joints");
}

// The comparison is inlined into every call; building the message is not.
inline void check_size(const Model& model, const VectorRef& v, const char* what) {
  if (v.size() != static_cast<Eigen::Index>(model.dof())) [[unlikely]] {
    throw_size_mismatch(model, v, what);
  }
}

/// Joint placements and motion subspaces only (parent_to_link, joint_motion): all the recursions in link
/// frames need. forward_kinematics() adds the base-frame placements.
void joint_placements(const Model& model, Data& data, const VectorRef& q);

}  // namespace ntvarm::detail
