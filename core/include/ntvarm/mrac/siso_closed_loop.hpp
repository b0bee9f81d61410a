// Closed-loop simulation of a single-input single-output plant, a first-order reference model and an
// adaptive controller, integrated together as one continuous-time ODE with a fixed RK4 step.
//
// The controller is any type with (s = controller state: adaptive parameters and filter states)
//   Eigen::VectorXd initial_state() const;
//   double control(double t, double y, double r, const Eigen::VectorXd& s) const;
//   Eigen::VectorXd state_rate(double t, double y, double e, double u, double r, const Eigen::VectorXd& s)
//   const; std::vector<std::string> parameter_names() const; Eigen::VectorXd parameters(double y, const
//   Eigen::VectorXd& s) const;   // applied parameter values
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ntvarm/mrac/mrac_run.hpp"
#include "ntvarm/mrac/rk4.hpp"

namespace ntvarm::mrac {

/// x' = derivative(t, x, u), y = output(x).
struct SisoPlant {
  std::string name;
  Eigen::VectorXd initial_state;
  std::function<double(const Eigen::VectorXd& x)> output;
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x, double u)> derivative;
};

/// y_m' = -a_m y_m + b_m r(t) (the thesis's (2.2), (5.3) with b_m = 1).
struct FirstOrderReferenceModel {
  double a_m = 10.0;
  double b_m = 1.0;
  std::function<double(double t)> reference;
  double initial_output = 0.0;
};

struct SimulationOptions {
  double duration = 10.0;  // [s]
  double step = 1e-4;      // RK4 step [s]
  int record_every = 1;    // record one sample every this many steps
  // The run stops and is flagged diverged when a state or the control exceeds this magnitude (or is not
  // finite).
  double divergence_limit = 1e6;
};

/// Throws std::invalid_argument naming the bad field (non-positive or non-finite duration/step/limit,
/// record_every < 1).
void validate(const SimulationOptions& options);
void validate(const SisoPlant& plant);
void validate(const FirstOrderReferenceModel& model);

template <class Controller>
MracRun simulate_siso(const SisoPlant& plant, const FirstOrderReferenceModel& model,
                      const Controller& controller, const SimulationOptions& options, std::string name) {
  validate(options);
  validate(plant);
  validate(model);
  const Eigen::Index np = plant.initial_state.size();
  const Eigen::VectorXd controller_initial = controller.initial_state();
  const Eigen::Index nc = controller_initial.size();

  // Closed-loop state: [plant state, model output, controller state].
  Eigen::VectorXd z(np + 1 + nc);
  z << plant.initial_state, model.initial_output, controller_initial;

  struct Signals {
    double y, ym, e, r, u;
  };
  auto signals = [&](double t, const Eigen::VectorXd& state) {
    Signals s{};
    s.y = plant.output(state.head(np));
    s.ym = state(np);
    s.e = s.y - s.ym;
    s.r = model.reference(t);
    s.u = controller.control(t, s.y, s.r, state.tail(nc));
    return s;
  };
  auto derivative = [&](double t, const Eigen::VectorXd& state) {
    const Signals s = signals(t, state);
    Eigen::VectorXd dz(state.size());
    dz.head(np) = plant.derivative(t, state.head(np), s.u);
    dz(np) = -model.a_m * s.ym + model.b_m * s.r;
    dz.tail(nc) = controller.state_rate(t, s.y, s.e, s.u, s.r, state.tail(nc));
    return dz;
  };

  MracRun run;
  run.name = std::move(name);
  run.column_names = {"time", "y_plant", "y_model", "error", "control", "reference"};
  for (const std::string& p : controller.parameter_names()) run.column_names.push_back(p);
  run.columns.resize(run.column_names.size());

  auto record = [&](double t, const Eigen::VectorXd& state) {
    const Signals s = signals(t, state);
    const Eigen::VectorXd p = controller.parameters(s.y, state.tail(nc));
    const double values[] = {t, s.y, s.ym, s.e, s.u, s.r};
    std::size_t c = 0;
    for (double v : values) run.columns[c++].push_back(v);
    for (Eigen::Index i = 0; i < p.size(); ++i) run.columns[c++].push_back(p(i));
    return s.u;
  };
  auto out_of_bounds = [&](const Eigen::VectorXd& state, double u) {
    return !state.allFinite() || !std::isfinite(u) ||
           state.cwiseAbs().maxCoeff() > options.divergence_limit || std::abs(u) > options.divergence_limit;
  };

  const long steps = std::lround(options.duration / options.step);
  double u = record(0.0, z);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * options.step;  // from the index, so time does not drift
    z = rk4_step(derivative, t, z, options.step);
    const double t_next = static_cast<double>(k + 1) * options.step;
    const bool at_record = (k + 1) % options.record_every == 0;
    u = controller.control(t_next, plant.output(z.head(np)), model.reference(t_next), z.tail(nc));
    if (out_of_bounds(z, u)) {
      run.summary.diverged = true;
      run.summary.divergence_time = t_next;
      break;
    }
    if (at_record) record(t_next, z);
  }
  return run;
}

}  // namespace ntvarm::mrac
