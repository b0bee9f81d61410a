#include "ntvarm/control/controller_registry.hpp"

#include <algorithm>
#include <stdexcept>

namespace ntvarm {

// Declares ntvarm_register_controller_NAME() for every NTVARM_REGISTER_CONTROLLER(NAME) in core/src/control.
#define NTVARM_CONTROLLER(name) NTVARM_REGISTER_CONTROLLER(name);
#include "ntvarm/control/registered_controllers.inc"
#undef NTVARM_CONTROLLER

void ControllerRegistry::add(ControllerRegistration registration) {
  if (registration.type.empty() || !registration.default_params || !registration.make)
    throw std::invalid_argument("ControllerRegistry::add: a registration needs a type, params and a factory");
  if (find(registration.type))
    throw std::invalid_argument("ControllerRegistry::add: type '" + registration.type + "' registered twice");
  entries_.push_back(std::move(registration));
}

std::vector<std::string> ControllerRegistry::types() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.type);
  return names;
}

const ControllerRegistration* ControllerRegistry::find(const std::string& type) const {
  for (const auto& e : entries_) {
    if (e.type == type) return &e;
  }
  return nullptr;
}

const ControllerRegistration& ControllerRegistry::at(const std::string& type) const {
  if (const auto* e = find(type)) return *e;
  std::string list;
  for (const auto& name : types()) list += (list.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown controller type '" + type + "' (known: " + list + ")");
}

std::unique_ptr<ControllerParamsBase> ControllerRegistry::read_params(const std::string& type,
                                                                      const ControllerParams& params,
                                                                      std::size_t dof) const {
  auto declared = at(type).default_params();
  config::ParamMapReader reader(params, dof, "controller type " + type);
  declared->visit(reader);
  reader.finish();
  return declared;
}

std::unique_ptr<Controller> ControllerRegistry::make(const std::string& type, const Model& model,
                                                     const ControllerParams& params) const {
  if (model.dof() == 0) throw std::invalid_argument("controller type " + type + ": the model has no joints");
  const auto declared = read_params(type, params, model.dof());
  return at(type).make(model, *declared);
}

std::vector<std::string> ControllerRegistry::parameter_keys(const std::string& type) const {
  auto declared = at(type).default_params();
  config::FieldNames names;
  declared->visit(names);
  return names.names;
}

ControllerRegistry core_controllers() {
  ControllerRegistry r;
#define NTVARM_CONTROLLER(name) r.add(ntvarm_register_controller_##name());
#include "ntvarm/control/registered_controllers.inc"
#undef NTVARM_CONTROLLER
  return r;
}

}  // namespace ntvarm
