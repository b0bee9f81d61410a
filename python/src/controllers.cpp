// ntvarm.controller(type, model, **params) and ntvarm.describe(): the core's controller registry from
// Python. The keyword arguments become the same key -> value map a scenario's `params:` gives, read by the
// registry against the type's declaration, so a bad key, size or value raises ValueError naming it (the
// registry's config::ParamError is a std::invalid_argument, which pybind11 turns into ValueError).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "py_model.hpp"

namespace py = pybind11;

namespace ntvarm::python {

namespace {

using Eigen::VectorXd;

config::ParamValue param_value(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return config::ParamValue{v.cast<bool>() ? 1.0 : 0.0};
  if (py::isinstance<py::str>(v)) return config::ParamValue(v.cast<std::string>());
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
    return config::ParamValue{v.cast<double>()};
  try {
    return config::ParamValue(v.cast<std::vector<double>>());
  } catch (const py::cast_error&) {
    throw std::invalid_argument("parameter '" + key + "': expected a number, a list of numbers or a name");
  }
}

ControllerParams param_map(const py::kwargs& kwargs) {
  ControllerParams out;
  for (const auto& [k, v] : kwargs) {
    const auto key = py::cast<std::string>(k);
    out[key] = param_value(key, v);
  }
  return out;
}

ControlInput control_input(double t, double dt, const VectorXd& q, const VectorXd& qd, const VectorXd& q_d,
                           const VectorXd& qd_d, const VectorXd& qdd_d) {
  return ControlInput{t, dt, q, qd, q_d, qd_d, qdd_d};
}

// A controller built by the registry, with the model it was built for kept alive beside it.
class PyController {
 public:
  PyController(std::shared_ptr<PyModel> model, std::unique_ptr<Controller> c)
      : model_(std::move(model)), controller_(std::move(c)) {}

  std::string type() const { return controller_->type(); }

  void reset(double t, const VectorXd& q, const VectorXd& qd, bool clear_adaptation) {
    ControlInput in;
    in.time = t;
    in.q = q;
    in.qd = qd;
    controller_->reset(in, clear_adaptation);
    last_time_.reset();
  }

  VectorXd update(double t, double dt, const VectorXd& q, const VectorXd& qd, const VectorXd& q_d,
                  const VectorXd& qd_d, const VectorXd& qdd_d) {
    VectorXd tau = controller_->update(control_input(t, dt, q, qd, q_d, qd_d, qdd_d));
    last_time_ = t;
    return tau;
  }

  /// update() with dt taken from the previous call's time (0 on the first call after construction or reset).
  VectorXd compute(double t, const VectorXd& q, const VectorXd& qd, const VectorXd& q_d, const VectorXd& qd_d,
                   const VectorXd& qdd_d) {
    const double dt = last_time_ ? t - *last_time_ : 0.0;
    return update(t, dt, q, qd, q_d, qd_d, qdd_d);
  }

  VectorXd adaptive_state() const { return controller_->adaptive_state(); }
  void restore_adaptive_state(const VectorXd& s) { controller_->restore_adaptive_state(s); }

 private:
  std::shared_ptr<PyModel> model_;
  std::unique_ptr<Controller> controller_;
  std::optional<double> last_time_;
};

// One dict per declared field: name, kind, default, unit, doc, shape, range, choices, required.
class Describer final : public config::FieldVisitor {
 public:
  py::list fields;

 protected:
  void number(const config::FieldInfo& i, double& v) override { add(i, "number", py::float_(v)); }
  void flag(const config::FieldInfo& i, bool& v) override { add(i, "flag", py::bool_(v)); }
  void count(const config::FieldInfo& i, std::uint64_t& v) override { add(i, "count", py::int_(v)); }
  void integer(const config::FieldInfo& i, std::int64_t& v) override { add(i, "integer", py::int_(v)); }
  void text(const config::FieldInfo& i, std::string& v) override { add(i, "text", py::str(v)); }
  void numbers(const config::FieldInfo& i, VectorXd& v) override {
    add(i, "numbers", py::cast(std::vector<double>(v.data(), v.data() + v.size())));
  }
  void matrix(const config::FieldInfo& i, Eigen::MatrixXd& v) override {
    const VectorXd values = config::values_from_matrix(i, v);
    add(i, "matrix", py::cast(std::vector<double>(values.data(), values.data() + values.size())));
  }
  void indices(const config::FieldInfo& i, std::vector<std::size_t>& v) override {
    add(i, "indices", py::cast(v));
  }
  void texts(const config::FieldInfo& i, std::vector<std::string>& v) override {
    add(i, "texts", py::cast(v));
  }
  void external(const config::FieldInfo& i, const config::External& v) override {
    add(i, v.type, py::str(v.value));
  }
  StructStart begin_struct(const config::FieldInfo& i) override {
    prefix_.push_back(i.name + ".");
    return StructStart::keep;
  }
  void end_struct(const config::FieldInfo&) override { prefix_.pop_back(); }

 private:
  void add(const config::FieldInfo& i, const std::string& kind, py::object value) {
    std::string name;
    for (const auto& p : prefix_) name += p;
    py::dict f;
    f["name"] = name + i.name;
    f["kind"] = kind;
    f["default"] = std::move(value);
    f["unit"] = i.unit;
    f["doc"] = i.doc;
    f["shape"] = config::shape_text(i);
    f["range"] = config::range_text(i);
    f["choices"] = i.choices;
    f["required"] = i.required;
    fields.append(f);
  }
  std::vector<std::string> prefix_;
};

py::dict describe_type(const ControllerRegistry& registry, const std::string& type) {
  const ControllerRegistration& r = registry.at(type);
  Describer d;
  r.default_params()->visit(d);
  py::dict out;
  out["type"] = r.type;
  out["doc"] = r.doc;
  py::dict caps;
  caps["adaptive_state"] = r.capabilities.adaptive_state;
  caps["takes_parameter_estimates"] = r.capabilities.takes_parameter_estimates;
  caps["uses_model"] = r.capabilities.uses_model;
  out["capabilities"] = caps;
  out["params"] = d.fields;
  return out;
}

}  // namespace

void bind_controllers(py::module_& m) {
  py::class_<PyController>(m, "Controller", R"(A controller of the core, built by ntvarm.controller().

Mirrors the C++ Controller: reset() when it becomes active, then update() once per control period with
the measured state and the reference; compute() is update() with dt taken from the previous call.)")
      .def_property_readonly("type", &PyController::type)
      .def("reset", &PyController::reset, py::arg("t"), py::arg("q"), py::arg("qd"),
           py::arg("clear_adaptation") = false,
           "Forget the time history and start from the measured state (adaptive parameters kept unless "
           "clear_adaptation).")
      .def("update", &PyController::update, py::arg("t"), py::arg("dt"), py::arg("q"), py::arg("qd"),
           py::arg("q_d"), py::arg("qd_d"), py::arg("qdd_d"),
           "One control step: the joint torque. dt: the period since the previous update (0 on the first).")
      .def("compute", &PyController::compute, py::arg("t"), py::arg("q"), py::arg("qd"), py::arg("q_d"),
           py::arg("qd_d"), py::arg("qdd_d"), "update() with dt = t - the previous call's t (0 at first).")
      .def("adaptive_state", &PyController::adaptive_state,
           "The adaptive state as a flat vector (empty for a non-adaptive law; Section 5.3's training).")
      .def("restore_adaptive_state", &PyController::restore_adaptive_state, py::arg("state"));

  m.def(
      "controller",
      [](const std::string& type, std::shared_ptr<PyModel> model, const py::kwargs& kwargs) {
        auto c = core_controllers().make(type, model->model, param_map(kwargs));
        return PyController(std::move(model), std::move(c));
      },
      py::arg("type"), py::arg("model").none(false),
      R"(A controller of the core registry, e.g. controller("performance_adaptive", arm, k=[30, 30]).

The keyword arguments are the type's declared parameters (see describe(type)), checked as in a scenario:
an unknown key, a wrong size or a value out of range raises ValueError naming it.)");
  m.def(
      "controller_types", [] { return core_controllers().types(); }, "The registered controller types.");
  m.def(
      "describe",
      [](const py::object& type) -> py::object {
        const ControllerRegistry registry = core_controllers();
        if (!type.is_none()) return describe_type(registry, type.cast<std::string>());
        py::list all;
        for (const auto& t : registry.types()) all.append(describe_type(registry, t));
        return all;
      },
      py::arg("type") = py::none(),
      "The controller types with their declared parameters (name, kind, default, unit, doc, shape, range, "
      "choices, required): a list of dicts, or one dict for `type`.");
}

}  // namespace ntvarm::python
