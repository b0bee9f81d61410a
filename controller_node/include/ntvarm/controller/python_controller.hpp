// Controller type `python`: a Controller whose law is a Python class, run by the node's embedded
// interpreter. The class is constructed once as Class(robot, dof, **args) (robot: the node's robot name or
// URDF path, so the law can build ntvarm.Model(robot)); every step calls
//   update(t, dt, q, qd, q_desired, qd_desired, qdd_desired) -> tau   (numpy arrays of the robot's size)
// and, when the law has one, reset(t, q, qd, clear_adaptation) when it becomes active. An exception raised
// by the law becomes a std::runtime_error carrying Python's message (the host falls back and counts it,
// like a NaN or a wrong-sized tau). Any thread may call update (the GIL is taken per call).
#pragma once

#include <memory>
#include <string>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/controller/python_controller_params.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::controller {

/// Imports the module and constructs the class; throws std::invalid_argument naming what failed (file
/// missing, import error, no such class, args not a JSON object, the constructor raised).
std::unique_ptr<Controller> make_python_controller(const Model& model, const PythonControllerParams& params,
                                                   const std::string& robot);

}  // namespace ntvarm::controller
