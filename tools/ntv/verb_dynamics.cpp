// ntv dynamics --robot NAME --q v1,v2,.. [--qd ..] [--qdd ..] [--lock J=V,..] [--chain BASE,TIP] [--strict]
//              [--json]
// Prints M(q), V(qd,q) qd, G(q) and the inverse-dynamics torque for a built-in robot, a URDF file or a robot
// specification (docs/robots.md), with the joint names in model order.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {

namespace {

struct DynamicsOptions {
  std::string robot = "thesis2link";
  std::vector<double> q, qd, qdd;
  RobotReductionOptions reduction;
  bool json = false;
};

Eigen::VectorXd as_vector(const std::vector<double>& values, std::size_t n, const char* name) {
  if (values.empty()) return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  if (values.size() != n) {
    throw std::invalid_argument(std::string("--") + name + " has " + std::to_string(values.size()) +
                                " values, the robot has " + std::to_string(n) + " joints");
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) throw std::invalid_argument(std::string("--") + name + " is not finite");
    v(static_cast<Eigen::Index>(i)) = values[i];
  }
  return v;
}

// nlohmann writes a non-finite number as null.
nlohmann::ordered_json json_vector(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::ordered_json json_matrix(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(json_vector(m.row(i).transpose()));
  return a;
}

int run_dynamics(const DynamicsOptions& o) {
  const LoadedRobot robot = load_robot_spec(o.robot, o.reduction.reduction());
  const Model& model = robot.model;
  for (const std::string& w : robot.warnings) std::fprintf(stderr, "ntv dynamics: warning: %s\n", w.c_str());
  Data data(model);
  const Eigen::VectorXd q = as_vector(o.q, model.dof(), "q");
  const Eigen::VectorXd qd = as_vector(o.qd, model.dof(), "qd");
  const Eigen::VectorXd qdd = as_vector(o.qdd, model.dof(), "qdd");
  const Eigen::MatrixXd m = inertia_matrix(model, data, q);
  const Eigen::VectorXd v_qd = coriolis_matrix(model, data, q, qd) * qd;
  const Eigen::VectorXd g = gravity_torque(model, data, q);
  const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
  // Finite inputs can still overflow (|qd| of 1e200 squares past the largest double): say so and fail.
  const bool finite = m.allFinite() && v_qd.allFinite() && g.allFinite() && tau.allFinite();
  if (o.json) {
    nlohmann::ordered_json j;
    j["joints"] = nlohmann::ordered_json::array();
    for (const Link& link : model.links) j["joints"].push_back(link.joint_name);
    j["M"] = json_matrix(m);
    j["Vqd"] = json_vector(v_qd);
    j["G"] = json_vector(g);
    j["tau"] = json_vector(tau);
    j["finite"] = finite;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::ostringstream os;
    os << "robot " << model.name << " (" << model.dof() << " joints:";
    for (const Link& link : model.links) os << " " << link.joint_name;
    os << ")\nM(q) =\n"
       << m << "\nV(qd,q) qd = " << v_qd.transpose() << "\nG(q) = " << g.transpose()
       << "\ntau = " << tau.transpose() << "\n";
    std::fputs(os.str().c_str(), stdout);
  }
  if (!finite) {
    std::fprintf(stderr,
                 "ntv dynamics: the result is not finite at this state (the values overflow a double)\n");
    return 1;
  }
  return 0;
}

}  // namespace

Run add_dynamics_verb(CLI::App& app) {
  auto options = std::make_shared<DynamicsOptions>();
  CLI::App* sub =
      app.add_subcommand("dynamics", "Inertia matrix, Coriolis, gravity and inverse dynamics at a state");
  sub->add_option("--robot", options->robot, "built-in robot name or URDF path")->capture_default_str();
  sub->add_option("--q", options->q, "joint positions, comma separated (default 0)")->delimiter(',');
  sub->add_option("--qd", options->qd, "joint velocities (default 0)")->delimiter(',');
  sub->add_option("--qdd", options->qdd, "joint accelerations (default 0)")->delimiter(',');
  add_robot_reduction_options(*sub, options->reduction);
  sub->add_flag("--json", options->json, "print one JSON object");
  return [options] { return run_dynamics(*options); };
}

}  // namespace ntvarm::cli
