#include "ntvarm/control/controller_factory.hpp"

namespace ntvarm {

std::vector<std::string> controller_types() { return core_controllers().types(); }

std::unique_ptr<Controller> make_controller(const std::string& type, const Model& model,
                                            const ControllerParams& params) {
  return core_controllers().make(type, model, params);
}

std::vector<std::string> controller_parameter_keys(const std::string& type) {
  return core_controllers().parameter_keys(type);
}

}  // namespace ntvarm
