#include "ntvarm/control/checks.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm {

namespace {

void check_vector(const Eigen::VectorXd& v, std::size_t dof, const std::string& controller,
                  const char* name) {
  if (v.size() != static_cast<Eigen::Index>(dof)) {
    throw std::invalid_argument(controller + ": " + name + " has " + std::to_string(v.size()) +
                                " entries, expected " + std::to_string(dof));
  }
  if (!v.allFinite()) throw std::invalid_argument(controller + ": " + name + " is not finite");
}

}  // namespace

void check_measured_state(const ControlInput& input, std::size_t dof, const std::string& controller) {
  check_vector(input.q, dof, controller, "q");
  check_vector(input.qd, dof, controller, "qd");
}

void check_control_input(const ControlInput& input, std::size_t dof, const std::string& controller) {
  check_measured_state(input, dof, controller);
  check_vector(input.q_desired, dof, controller, "q_desired");
  check_vector(input.qd_desired, dof, controller, "qd_desired");
  check_vector(input.qdd_desired, dof, controller, "qdd_desired");
  if (!std::isfinite(input.time)) throw std::invalid_argument(controller + ": time is not finite");
  if (!std::isfinite(input.dt) || input.dt < 0.0) {
    throw std::invalid_argument(controller + ": dt must be finite and >= 0, got " + std::to_string(input.dt));
  }
}

Eigen::VectorXd diagonal_gain(const Eigen::VectorXd& gain, Eigen::Index dof, const std::string& controller,
                              const std::string& name) {
  Eigen::VectorXd g;
  if (gain.size() == 1) {
    g = Eigen::VectorXd::Constant(dof, gain(0));
  } else if (gain.size() == dof) {
    g = gain;
  } else {
    throw std::invalid_argument(controller + ": gain " + name + " has " + std::to_string(gain.size()) +
                                " entries, expected 1 or " + std::to_string(dof));
  }
  if (!g.allFinite() || (g.array() <= 0.0).any()) {
    throw std::invalid_argument(controller + ": gain " + name + " must be finite and positive");
  }
  return g;
}

void check_scalar(double value, const std::string& controller, const std::string& name, bool positive) {
  if (!std::isfinite(value) || value < 0.0 || (positive && value == 0.0)) {
    throw std::invalid_argument(controller + ": " + name + " must be finite and " +
                                (positive ? "positive" : "non-negative") + ", got " + std::to_string(value));
  }
}

}  // namespace ntvarm
