// ntvarm.Model's C++ side, shared by the parts of the module that take a model (dynamics, controllers).
#pragma once

#include <string>
#include <vector>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::python {

// A model and its scratch space. Not thread-safe, like a Pinocchio Data: one per thread.
struct PyModel {
  explicit PyModel(LoadedRobot loaded)
      : model(std::move(loaded.model)),
        data(model),
        notes(std::move(loaded.notes)),
        warnings(std::move(loaded.warnings)) {}
  Model model;
  Data data;
  std::vector<std::string> notes, warnings;
};

}  // namespace ntvarm::python
