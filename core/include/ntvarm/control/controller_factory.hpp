// Building the core's controllers by name from a plain key -> values map (config/param_map.hpp), so that a
// configuration layer (YAML, CLI, Python) can fill it without the core knowing the file format. A shortcut
// for core_controllers() (controller_registry.hpp), where every type's parameters are declared: `ntv
// describe controllers` and docs/controllers.md list them with their defaults, units and ranges.
//
// A gain is one value (all joints) or one per joint, a flag is 0/1 or true/false, an enum a name. Keys not
// given keep the defaults of the controller's params struct. Unknown type, unknown key, wrong value size, an
// out-of-range or non-finite value -> std::invalid_argument naming it (config::ParamError for a key).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// The type names make_controller() accepts.
std::vector<std::string> controller_types();

/// The keys a type accepts (throws std::invalid_argument for an unknown type).
std::vector<std::string> controller_parameter_keys(const std::string& type);

/// `model` is the controller's model of the robot (the plant's, unless a mismatch is wanted).
std::unique_ptr<Controller> make_controller(const std::string& type, const Model& model,
                                            const ControllerParams& params = {});

}  // namespace ntvarm
