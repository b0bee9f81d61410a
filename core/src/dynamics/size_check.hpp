#pragma once

#include <stdexcept>
#include <string>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm::detail {

inline void check_size(const Model& model, const VectorRef& v, const char* what) {
  if (v.size() != static_cast<Eigen::Index>(model.dof())) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) + " entries, model '" +
                                model.name + "' has " + std::to_string(model.dof()) + " joints");
  }
}

}  // namespace ntvarm::detail
