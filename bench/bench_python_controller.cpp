// Per-step cost of a control law written in Python (controller type `python`, the node's embedded
// interpreter) against the same law in C++ (pd_gravity):
//   build/bin/bench_python_controller [--module tests/python/pd_gravity_law.py] [--class PdGravityLaw]
//                                     [--robot thesis2link] [--steps N] [--rounds R]
// prints one JSON object: cpp_us_per_step, python_us_per_step, python_extra_us_per_step (medians over the
// rounds), bit_identical (every torque of the two laws equal), and every round's figures.
//
// What is measured: Controller::update() as the controller node's host calls it, built through the node's
// registry (node_controller_registry with the node's Python factory), on the thread that started the
// interpreter (the lockstep loop's case; the GIL is taken and released per call). The inputs follow
// q_d = 1 + sin(pi t) at 500 Hz with the measured state a little off it; the rounds alternate the two laws
// so that the machine's load affects both alike.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/controller/python_controller.hpp"
#include "ntvarm/io/robots.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::vector<ntvarm::ControlInput> inputs(std::size_t dof, std::size_t steps) {
  std::vector<ntvarm::ControlInput> out(steps);
  const double dt = 0.002;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    auto& in = out[k];
    in.time = t;
    in.dt = k == 0 ? 0.0 : dt;
    const auto n = static_cast<Eigen::Index>(dof);
    in.q_desired = Eigen::VectorXd::Constant(n, 1.0 + std::sin(M_PI * t));
    in.qd_desired = Eigen::VectorXd::Constant(n, M_PI * std::cos(M_PI * t));
    in.qdd_desired = Eigen::VectorXd::Constant(n, -M_PI * M_PI * std::sin(M_PI * t));
    in.q = in.q_desired + Eigen::VectorXd::LinSpaced(n, 0.01, 0.02) * std::cos(3.0 * t);
    in.qd = in.qd_desired + Eigen::VectorXd::LinSpaced(n, 0.05, -0.05) * std::sin(3.0 * t);
  }
  return out;
}

// Mean microseconds per update over the inputs; the torques go to `taus`.
double time_updates(ntvarm::Controller& c, const std::vector<ntvarm::ControlInput>& in,
                    std::vector<Eigen::VectorXd>& taus) {
  c.reset(in.front(), true);
  taus.resize(in.size());
  const auto start = Clock::now();
  for (std::size_t k = 0; k < in.size(); ++k) taus[k] = c.update(in[k]);
  const std::chrono::duration<double, std::micro> took = Clock::now() - start;
  return took.count() / static_cast<double>(in.size());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_python_controller: per-step cost of a Python law against the C++ pd_gravity"};
  std::string module = NTVARM_SOURCE_DIR "/tests/python/pd_gravity_law.py", cls = "PdGravityLaw";
  std::string robot = "thesis2link";
  std::size_t steps = 5000, rounds = 5;
  app.add_option("--module", module, "the law's Python file")->capture_default_str();
  app.add_option("--class", cls, "its class")->capture_default_str();
  app.add_option("--robot", robot, "built-in robot name or URDF path")->capture_default_str();
  app.add_option("--steps", steps, "updates per round")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "rounds per law")->capture_default_str()->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const ntvarm::Model model = ntvarm::load_robot(robot);
    const auto registry = ntvarm::controller::node_controller_registry(
        false, [&robot](const ntvarm::Model& m, const ntvarm::controller::PythonControllerParams& p) {
          return ntvarm::controller::make_python_controller(m, p, robot);
        });
    auto cpp = registry.make("pd_gravity", model, {});
    auto python = registry.make("python", model, {{"module", module}, {"class", cls}});
    const auto in = inputs(model.dof(), steps);
    std::vector<Eigen::VectorXd> cpp_tau, python_tau;
    time_updates(*cpp, in, cpp_tau);  // warm-up
    time_updates(*python, in, python_tau);
    std::vector<double> cpp_us, python_us;
    bool identical = true;
    for (std::size_t r = 0; r < rounds; ++r) {
      const bool python_first = r % 2 == 1;
      if (python_first) python_us.push_back(time_updates(*python, in, python_tau));
      cpp_us.push_back(time_updates(*cpp, in, cpp_tau));
      if (!python_first) python_us.push_back(time_updates(*python, in, python_tau));
      for (std::size_t k = 0; k < steps; ++k) identical = identical && cpp_tau[k] == python_tau[k];
    }
    nlohmann::json out;
    out["robot"] = robot;
    out["module"] = module;
    out["class"] = cls;
    out["steps"] = steps;
    out["rounds"] = rounds;
    out["cpp_us_per_step"] = median(cpp_us);
    out["python_us_per_step"] = median(python_us);
    out["python_extra_us_per_step"] = median(python_us) - median(cpp_us);
    out["bit_identical"] = identical;
    out["cpp_us_per_step_rounds"] = cpp_us;
    out["python_us_per_step_rounds"] = python_us;
    std::printf("%s\n", out.dump(2).c_str());
    // The laws are destroyed before the interpreter (a static of the Python controller library).
    cpp.reset();
    python.reset();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_python_controller: %s\n", e.what());
    return 2;
  }
}
