// The compiled part of the `ntvarm` Python package; ntvarm/__init__.py re-exports it.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(_ntvarm, m) {
  m.doc() = "ntvarm: adaptive control of robot manipulators (dynamics, controllers, recordings)";
  m.attr("bin_dir") = NTVARM_BIN_DIR;
  ntvarm::python::bind_dynamics(m);
  ntvarm::python::bind_recording(m);
  ntvarm::python::bind_controllers(m);
}
