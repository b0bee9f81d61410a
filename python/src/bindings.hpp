// One function per part of the Python module, each in its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace ntvarm::python {

void bind_dynamics(pybind11::module_& m);
void bind_recording(pybind11::module_& m);
void bind_controllers(pybind11::module_& m);

}  // namespace ntvarm::python
