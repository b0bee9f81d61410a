// ntvarm.Model and the dynamics as free functions over it (Pinocchio's style; the scratch Data lives inside
// the Python Model, so a user never sees it). Every function checks the sizes of its vectors against the
// model and raises ValueError otherwise; results are new numpy arrays (copies, safe to keep).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>

#include "bindings.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/filtered_regressor.hpp"
#include "ntvarm/io/robots.hpp"
#include "py_model.hpp"

namespace py = pybind11;

namespace ntvarm::python {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<std::string> joint_names(const Model& m) {
  std::vector<std::string> out;
  for (const auto& l : m.links) out.push_back(l.joint_name);
  return out;
}

std::vector<std::string> link_names(const Model& m) {
  std::vector<std::string> out;
  for (const auto& l : m.links) out.push_back(l.name);
  return out;
}

RobotReduction reduction(const py::dict& lock, const py::object& chain, bool strict) {
  RobotReduction r;
  for (const auto& [k, v] : lock) r.lock.emplace_back(py::cast<std::string>(k), py::cast<double>(v));
  if (!chain.is_none()) {
    const auto c = py::cast<std::pair<std::string, std::string>>(chain);
    r.chain_base = c.first;
    r.chain_tip = c.second;
  }
  r.strict = strict;
  return r;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  // The core's std::invalid_argument (wrong sizes, unknown robot) arrives in Python as ValueError.
  py::class_<PyModel, std::shared_ptr<PyModel>>(m, "Model", R"(A robot model: a kinematic tree of rigid links.

Model(robot, lock={}, chain=None, strict=False)

robot: a built-in name (ntvarm.robot_names()), a URDF path, or a robot specification (YAML text or a
.yaml path: {file, lock, chain, strict}). lock: {joint name: position} freezes joints; chain: (base link,
tip link) keeps the serial chain between them. strict: refuse what the loader would only warn about.)")
      .def(py::init([](const std::string& robot, const py::dict& lock, const py::object& chain, bool strict) {
             return std::make_shared<PyModel>(load_robot_spec(robot, reduction(lock, chain, strict)));
           }),
           py::arg("robot"), py::arg("lock") = py::dict(), py::arg("chain") = py::none(),
           py::arg("strict") = false)
      .def_property_readonly("name", [](const PyModel& p) { return p.model.name; })
      .def_property_readonly(
          "dof", [](const PyModel& p) { return p.model.dof(); }, "number of joints")
      .def_property_readonly(
          "joint_names", [](const PyModel& p) { return joint_names(p.model); },
          "joint names in model order (a depth-first walk of the tree)")
      .def_property_readonly("link_names", [](const PyModel& p) { return link_names(p.model); })
      .def_property_readonly(
          "parents",
          [](const PyModel& p) {
            std::vector<int> out;
            for (std::size_t i = 0; i < p.model.dof(); ++i) out.push_back(p.model.parent(i));
            return out;
          },
          "parent link index of each link (-1: the base)")
      .def_property_readonly(
          "notes", [](const PyModel& p) { return p.notes; }, "what the loader ignored")
      .def_property_readonly(
          "warnings", [](const PyModel& p) { return p.warnings; }, "what the loader tolerated")
      .def_property_readonly(
          "parameters",
          [](const PyModel& p) {
            VectorXd v = inertial_parameters(p.model);
            return v;
          },
          "inertial parameters, 10 per link: [m, m c_x, m c_y, m c_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] about "
          "the "
          "link frame (the thesis's 7.43)")
      .def(
          "with_parameters",
          [](const PyModel& p, const VectorXd& parameters) {
            LoadedRobot l;
            l.model = with_inertial_parameters(p.model, parameters);
            return std::make_shared<PyModel>(std::move(l));
          },
          py::arg("parameters"), "a copy of the model with other inertial parameters (10 per link)")
      .def("__repr__", [](const PyModel& p) {
        return "<ntvarm.Model '" + p.model.name + "', " + std::to_string(p.model.dof()) + " joints>";
      });

  m.def("robot_names", &robot_names, "the built-in and shipped robot names");

  m.def(
      "rnea",
      [](PyModel& p, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) -> VectorXd {
        return rnea(p.model, p.data, q, qd, qdd);
      },
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("qdd"),
      "Inverse dynamics tau = M(q) qdd + V(qd, q) qd + G(q) by recursive Newton-Euler (3.6-3.15).");
  m.def(
      "inertia_matrix",
      [](PyModel& p, const VectorXd& q) -> MatrixXd { return inertia_matrix(p.model, p.data, q); },
      py::arg("model"), py::arg("q"), "The inertia matrix M(q) (3.1) by the composite-rigid-body algorithm.");
  m.def(
      "coriolis",
      [](PyModel& p, const VectorXd& q, const VectorXd& qd) -> MatrixXd {
        return coriolis_matrix(p.model, p.data, q, qd);
      },
      py::arg("model"), py::arg("q"), py::arg("qd"),
      "The Coriolis/centrifugal matrix V(qd, q) from the Christoffel symbols (Section 3.1), the one with "
      "dM/dt - 2V skew-symmetric (3.16, 6.8).");
  m.def(
      "coriolis_tensor",
      [](PyModel& p, const VectorXd& q) -> MatrixXd { return coriolis_tensor_matrix(p.model, p.data, q); },
      py::arg("model"), py::arg("q"),
      "V_m(q), n x n^2, with V(qd, q) x = V_m(q) (qd kron x) (Property 6.3).");
  m.def(
      "gravity", [](PyModel& p, const VectorXd& q) -> VectorXd { return gravity_torque(p.model, p.data, q); },
      py::arg("model"), py::arg("q"), "The gravity torque G(q).");
  m.def(
      "regressor",
      [](PyModel& p, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) -> MatrixXd {
        return regressor(p.model, p.data, q, qd, qdd);
      },
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("qdd"),
      "The regressor Y(q, qd, qdd), n x 10n, with Y @ model.parameters = rnea(q, qd, qdd) (1.2, 4.15).");
  m.def(
      "forward_dynamics",
      [](PyModel& p, const VectorXd& q, const VectorXd& qd, const VectorXd& tau) -> VectorXd {
        return forward_dynamics(p.model, p.data, q, qd, tau);
      },
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("tau"),
      "qdd = M(q)^-1 (tau - V(qd, q) qd - G(q)).");

  py::class_<FilteredRegressor>(m, "FilteredRegressor",
                                R"(The acceleration-free linear parameterization (7.32-7.56).

With p = M(q) qd = Y_p zeta and b = dK/dq - G = Y_b zeta, the filtered torque u = tau / (D + sigma) equals
W zeta + F_* with W = Y_p - sigma LP(Y_p) - LP(Y_b) over the unknown links (7.56). Feed one sample per
period with update(q, qd, tau); the torque is taken as held over the period (exact zero-order hold).)")
      .def(py::init([](const PyModel& p, double sigma, double dt, std::vector<int> unknown_links) {
             FilteredRegressorOptions o;
             o.sigma = sigma;
             o.dt = dt;
             o.unknown_links = std::move(unknown_links);
             return FilteredRegressor(p.model, o);
           }),
           py::arg("model"), py::arg("sigma") = 10.0, py::arg("dt") = 1e-3,
           py::arg("unknown_links") = std::vector<int>{})
      .def("update", &FilteredRegressor::update, py::arg("q"), py::arg("qd"), py::arg("tau"))
      .def("reset", &FilteredRegressor::reset)
      .def_property_readonly(
          "regressor", [](const FilteredRegressor& f) -> MatrixXd { return f.regressor(); },
          "W (7.56), n x 10 m for m unknown links")
      .def_property_readonly(
          "filtered_torque", [](const FilteredRegressor& f) -> VectorXd { return f.filtered_torque(); },
          "u = tau / (D + sigma) (7.57)")
      .def_property_readonly(
          "known_part", [](const FilteredRegressor& f) -> VectorXd { return f.known_part(); }, "F_* (7.36)")
      .def_property_readonly("target", &FilteredRegressor::target, "u - F_*: what W zeta must explain")
      .def_property_readonly("unknown_links", &FilteredRegressor::unknown_links);
}

}  // namespace ntvarm::python
