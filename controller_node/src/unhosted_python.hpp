// A `python` controller in a process without the embedded interpreter (the launcher checking a scenario,
// `ntv describe`): its declared parameters are checked, but it cannot compute a torque. The module file is
// not looked for here: the node may run on another host or in another directory; the node checks it.
#pragma once

#include <memory>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/controller/python_controller_params.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::controller {

/// The controller's update() throws std::logic_error (a host running it falls back).
std::unique_ptr<Controller> make_unhosted_python(const Model& model, const PythonControllerParams& params);

}  // namespace ntvarm::controller
