// The declared parameters of controller type `python`: a control law written in Python, hosted by the
// controller node's embedded interpreter (python_controller.hpp). Declared here, apart from the interpreter,
// so that everything that checks a scenario (the launcher, `ntv describe`) knows the type without linking
// Python.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::controller {

struct PythonControllerParams {
  std::string module;      // path of the .py file
  std::string class_name;  // declared as `class`
  std::string args = "{}";

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(module)
                 .doc("the law's Python file (absolute, or relative to the node's working directory)")
                 .required());
    auto cls = config::field("class", &class_name);
    a->Visit(cls.doc("the class in it: Class(robot, dof, **args) with update(t, dt, q, qd, q_d, qd_d, qdd_d)")
                 .required());
    a->Visit(NTVARM_FIELD(args).doc("keyword arguments of the class, a JSON object"));
  }
};

/// Builds a Python law (given by the controller node, which embeds the interpreter).
using PythonLawFactory =
    std::function<std::unique_ptr<Controller>(const Model& model, const PythonControllerParams& params)>;

}  // namespace ntvarm::controller
