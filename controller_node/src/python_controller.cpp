#include "ntvarm/controller/python_controller.hpp"

#include <pybind11/eigen.h>
#include <pybind11/embed.h>

#include <filesystem>
#include <stdexcept>

#include "embedded_python.hpp"
#include "ntvarm/control/checks.hpp"

namespace py = pybind11;

namespace ntvarm::controller {

namespace {

// Every pybind11 object below is created, used and released with the GIL held.
class PythonController final : public Controller {
 public:
  PythonController(py::object law, std::size_t dof, std::string label)
      : law_(std::move(law)), update_(law_.attr("update")), dof_(dof), label_(std::move(label)) {}

  ~PythonController() override {
    py::gil_scoped_acquire gil;
    update_ = py::object();
    law_ = py::object();
  }

  std::string type() const override { return "python"; }

  void reset(const ControlInput& measured, bool clear_adaptation) override {
    check_measured_state(measured, dof_, type());
    py::gil_scoped_acquire gil;
    try {
      if (py::hasattr(law_, "reset"))
        law_.attr("reset")(measured.time, measured.q, measured.qd, clear_adaptation);
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(label_ + ".reset raised " + e.what());
    }
  }

  Eigen::VectorXd update(const ControlInput& in) override {
    check_control_input(in, dof_, type());
    py::gil_scoped_acquire gil;
    try {
      const py::object tau =
          update_(in.time, in.dt, in.q, in.qd, in.q_desired, in.qd_desired, in.qdd_desired);
      return tau.cast<Eigen::VectorXd>();
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(label_ + ".update raised " + e.what());
    } catch (const py::cast_error&) {
      throw std::runtime_error(label_ + ".update returned something that is not a vector of numbers");
    }
  }

 private:
  py::object law_;
  py::object update_;  // the bound method, looked up once
  std::size_t dof_;
  std::string label_;
};

}  // namespace

std::unique_ptr<Controller> make_python_controller(const Model& model, const PythonControllerParams& params,
                                                   const std::string& robot) {
  namespace fs = std::filesystem;
  const std::string label = params.class_name + " (" + params.module + ")";
  const fs::path file = fs::absolute(params.module);
  if (!fs::is_regular_file(file))
    throw std::invalid_argument("controller type python: module '" + params.module + "' is not a file");
  ensure_embedded_python();
  py::gil_scoped_acquire gil;
  try {
    const py::module_ sys = py::module_::import("sys");
    py::list path = sys.attr("path");
    // The law's own folder, then the ntvarm package of this build (for ntvarm.Model, ntvarm.gravity).
    for (const std::string& dir : {file.parent_path().string(), std::string(NTVARM_PYTHON_PACKAGE_DIR)}) {
      if (!path.contains(dir)) path.insert(0, dir);
    }
    const py::module_ util = py::module_::import("importlib.util");
    const std::string name = "ntvarm_law_" + file.stem().string();
    const py::object spec = util.attr("spec_from_file_location")(name, file.string());
    const py::object module = util.attr("module_from_spec")(spec);
    spec.attr("loader").attr("exec_module")(module);
    if (!py::hasattr(module, params.class_name.c_str()))
      throw std::invalid_argument("controller type python: " + params.module + " has no class '" +
                                  params.class_name + "'");
    const py::object args = py::module_::import("json").attr("loads")(params.args);
    if (!py::isinstance<py::dict>(args))
      throw std::invalid_argument("controller type python: args must be a JSON object, got " + params.args);
    py::object law = module.attr(params.class_name.c_str())(robot, model.dof(), **args);
    if (!py::hasattr(law, "update"))
      throw std::invalid_argument("controller type python: " + label + " has no update method");
    return std::make_unique<PythonController>(std::move(law), model.dof(), label);
  } catch (const py::error_already_set& e) {
    throw std::invalid_argument("controller type python: " + label + ": " + e.what());
  }
}

}  // namespace ntvarm::controller
