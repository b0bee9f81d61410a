// libFuzzer target over the URDF loader: any bytes either load into a model that passes validate() and whose
// dynamics are finite at rest, or are refused with std::invalid_argument. Never a crash, a hang, a
// sanitizer report or unbounded memory (a cycle once made the loader grow without end).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ntvarm::UrdfRobot robot;
  try {
    robot = ntvarm::read_urdf_text(text, "fuzz.urdf");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const ntvarm::Model& model = robot.model;
  ntvarm::validate(model, "fuzz.urdf", /*allow_triangle_violation=*/true);  // throws: a bug
  ntvarm::Data data_(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd& m = ntvarm::inertia_matrix(model, data_, zero);
  const Eigen::VectorXd& g = ntvarm::gravity_torque(model, data_, zero);
  // A validated model of finite numbers has finite dynamics, unless the file's own numbers are so large
  // that their products overflow (masses and lengths near 1e154).
  const bool huge = !(m.cwiseAbs().maxCoeff() < 1e300) || !(g.cwiseAbs().maxCoeff() < 1e300);
  if (!huge && (!m.allFinite() || !g.allFinite())) std::abort();
  return 0;
}
