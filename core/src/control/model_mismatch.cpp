#include "ntvarm/control/model_mismatch.hpp"

#include <stdexcept>
#include <string>

namespace ntvarm {

Model scale_inertial_parameters(const Model& model, const Eigen::VectorXd& scale) {
  const auto n = static_cast<Eigen::Index>(model.dof());
  if (scale.size() != 1 && scale.size() != n) {
    throw std::invalid_argument("parameter_scale: expected 1 or " + std::to_string(n) + " factors, got " +
                                std::to_string(scale.size()));
  }
  if (!scale.allFinite() || (scale.array() <= 0.0).any()) {
    throw std::invalid_argument("parameter_scale: factors must be finite and positive");
  }
  Eigen::VectorXd p = inertial_parameters(model);
  for (Eigen::Index i = 0; i < n; ++i)
    p.segment<kParametersPerLink>(kParametersPerLink * i) *= scale(scale.size() == 1 ? 0 : i);
  return with_inertial_parameters(model, p);
}

Model ModelMismatch::apply(const Model& model) const {
  if (parameter_scale.size() != 0 && model_parameters.size() != 0)
    throw std::invalid_argument("give parameter_scale or model_parameters, not both");
  if (parameter_scale.size() != 0) return scale_inertial_parameters(model, parameter_scale);
  if (model_parameters.size() != 0) return with_inertial_parameters(model, model_parameters);
  return model;
}

}  // namespace ntvarm
