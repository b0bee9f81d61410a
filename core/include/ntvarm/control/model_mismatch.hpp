// Deliberately wrong controller models, to study the robustness of model-based laws (4.3, 4.4, 7.2).
#pragma once

#include <Eigen/Core>

#include "ntvarm/config/field.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// The model with every inertial parameter of link i multiplied by scale(i) (or by scale(0) for all links
/// when scale has one entry). Scaling all ten parameters of a link scales its mass, keeps its centre of mass
/// and scales its inertia, so M, V and G of a uniformly scaled model are exactly s M, s V, s G.
/// Throws std::invalid_argument for a wrong size or a non-finite or non-positive factor.
Model scale_inertial_parameters(const Model& model, const Eigen::VectorXd& scale);

/// The controller's model as a configuration gives it: the plant's, scaled per link, or with replaced
/// inertial parameters (for the model-based laws, 4.1-4.4).
struct ModelMismatch {
  Eigen::VectorXd parameter_scale;   // empty: not scaled
  Eigen::VectorXd model_parameters;  // empty: not replaced

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(parameter_scale)
                 .doc("scale the controller model's inertial parameters per link (1 or n factors)")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(model_parameters)
                 .doc("replace the controller model's inertial parameters (10 per link)")
                 .shape(Shape::per_parameter));
  }

  /// Throws std::invalid_argument when both are given, or for a wrong size.
  Model apply(const Model& model) const;
};

/// A model-based law's registered configuration: its own parameters and the model it is given.
template <class Law>
struct WithModelMismatch {
  Law law;
  ModelMismatch model;

  template <class Archive>
  void Serialize(Archive* a) {
    law.Serialize(a);
    model.Serialize(a);
  }
};

}  // namespace ntvarm
