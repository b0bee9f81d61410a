// Deliberately wrong controller models, to study the robustness of model-based laws (4.3, 4.4, 7.2).
#pragma once

#include <Eigen/Core>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// The model with every inertial parameter of link i multiplied by scale(i) (or by scale(0) for all links
/// when scale has one entry). Scaling all ten parameters of a link scales its mass, keeps its centre of mass
/// and scales its inertia, so M, V and G of a uniformly scaled model are exactly s M, s V, s G.
/// Throws std::invalid_argument for a wrong size or a non-finite or non-positive factor.
Model scale_inertial_parameters(const Model& model, const Eigen::VectorXd& scale);

}  // namespace ntvarm
