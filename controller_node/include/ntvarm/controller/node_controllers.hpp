// The controller types a controller node can host: every type of core_controllers(), `python` (a law
// written in Python, python_controller_params.hpp) and, only when asked for, test-only types that misbehave
// on purpose. `ntv describe controllers` lists them with their parameters.
//
// Test-only type (allow_test_types): nan_after {after: N, plus pd_gravity's keys}: a PD + gravity law whose
// (N+1)-th update after construction returns NaN torques, and every later one too.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/control/controller_factory.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/controller/python_controller_params.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::controller {

/// core_controllers(), `python`, plus the test-only types with allow_test_types. `python` builds the Python
/// laws; without it (a process without the interpreter, e.g. the launcher checking a scenario) a python
/// controller's declared parameters are checked, but it cannot run.
ControllerRegistry node_controller_registry(bool allow_test_types, const PythonLawFactory& python = {});

/// Type names make_node_controller() accepts (test-only types only with allow_test_types).
std::vector<std::string> node_controller_types(bool allow_test_types);

/// Throws std::invalid_argument for an unknown type or key, a wrong value size or a non-finite value.
std::unique_ptr<Controller> make_node_controller(const std::string& type, const Model& model,
                                                 const ControllerParams& params, bool allow_test_types,
                                                 const PythonLawFactory& python = {});

}  // namespace ntvarm::controller
