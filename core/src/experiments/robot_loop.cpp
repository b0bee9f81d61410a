#include "ntvarm/experiments/robot_loop.hpp"

#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>
#include <string>

#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/dynamics/integrators.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm::experiments {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check(const RobotLoopScenario& s) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("robot loop: " + what); };
  if (!(std::isfinite(s.duration) && s.duration > 0.0)) fail("duration must be > 0");
  if (!(std::isfinite(s.control_rate) && s.control_rate > 0.0)) fail("control_rate must be > 0");
  if (!(std::isfinite(s.plant_max_step) && s.plant_max_step > 0.0)) fail("plant_max_step must be > 0");
  if (s.state_delay_steps < 0) fail("state_delay_steps must be >= 0");
  if (!(std::isfinite(s.noise_amplitude) && s.noise_amplitude >= 0.0)) fail("noise_amplitude must be >= 0");
  if (!(std::isfinite(s.frequency) && s.frequency >= 0.0) || !std::isfinite(s.step_target))
    fail("frequency and step_target must be finite (frequency >= 0)");
  if (!(s.payload_mass_after > 0.0)) fail("payload_mass_after must be > 0");
  if (!(s.divergence_error > 0.0)) fail("divergence_error must be > 0");
  if (std::isnan(s.transient_end) || std::isnan(s.payload_change_time))
    fail("transient_end and payload_change_time must not be NaN");
}

}  // namespace

void desired_motion(DesiredPath path, double step_target, double frequency, double t, Eigen::VectorXd& q,
                    Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
  switch (path) {
    case DesiredPath::step:
      q.setConstant(step_target);
      qd.setZero();
      qdd.setZero();
      return;
    case DesiredPath::sine: {
      const double w = 2.0 * kPi * frequency;
      q.setConstant(1.0 + std::sin(w * t));
      qd.setConstant(w * std::cos(w * t));
      qdd.setConstant(-w * w * std::sin(w * t));
      return;
    }
    case DesiredPath::one_minus_cosine: {
      const double w = kPi * frequency;
      q.setConstant(1.0 - std::cos(w * t));
      qd.setConstant(w * std::sin(w * t));
      qdd.setConstant(w * w * std::cos(w * t));
      return;
    }
  }
  throw std::invalid_argument("robot loop: unknown desired path");
}

RobotLoopSummary simulate_robot_loop(const RobotLoopScenario& sc, Controller& controller,
                                     const RobotLoopObserver& observer) {
  check(sc);
  Model model = builtin_robot("thesis2link");
  Data data(model);
  const Model heavy = thesis_two_link(0.7, 0.5, 10.0, sc.payload_mass_after);
  const Eigen::Index n = static_cast<Eigen::Index>(model.dof());
  const double h = 1.0 / sc.control_rate;
  const int substeps = std::max(1, static_cast<int>(std::ceil(h / sc.plant_max_step - 1e-9)));
  const double h_plant = h / substeps;
  const long steps = static_cast<long>(std::llround(sc.duration * sc.control_rate));

  std::mt19937_64 rng(sc.seed);
  std::uniform_real_distribution<double> noise(-sc.noise_amplitude, sc.noise_amplitude);

  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), qd = Eigen::VectorXd::Zero(n);
  // The states the controller has yet to see: front = the one it sees now.
  std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pending;
  for (int i = 0; i < sc.state_delay_steps; ++i) pending.emplace_back(q, qd);

  ControlInput in;
  in.q_desired.resize(n);
  in.qd_desired.resize(n);
  in.qdd_desired.resize(n);
  in.q = q;
  in.qd = qd;
  controller.reset(in, true);

  RobotLoopSummary sum;
  sum.max_abs_error_after_transient = Eigen::VectorXd::Zero(n);
  sum.max_abs_error = Eigen::VectorXd::Zero(n);
  sum.torque_max = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd square_after = Eigen::VectorXd::Zero(n);
  long samples_after = 0;
  bool payload_changed = false;
  const auto diverge = [&](double t) {
    sum.stable = false;
    sum.divergence_time = t;
  };

  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    if (!payload_changed && t >= sc.payload_change_time) {
      model = heavy;  // same structure: data stays valid
      payload_changed = true;
    }
    desired_motion(sc.path, sc.step_target, sc.frequency, t, in.q_desired, in.qd_desired, in.qdd_desired);
    const Eigen::VectorXd e = q - in.q_desired;
    if (!q.allFinite() || !qd.allFinite() || e.cwiseAbs().maxCoeff() > sc.divergence_error) {
      diverge(t);
      break;
    }
    pending.emplace_back(q, qd);
    in.q = pending.front().first;
    in.qd = pending.front().second;
    pending.pop_front();
    if (sc.noise_amplitude > 0.0) {
      for (Eigen::Index i = 0; i < n; ++i) in.q(i) += noise(rng);
      for (Eigen::Index i = 0; i < n; ++i) in.qd(i) += noise(rng);
    }
    in.time = t;
    in.dt = k == 0 ? 0.0 : h;
    Eigen::VectorXd tau;
    try {
      tau = controller.update(in);
    } catch (const std::runtime_error&) {  // an adaptive state overflowed
      diverge(t);
      break;
    }
    if (!tau.allFinite()) {
      diverge(t);
      break;
    }
    sum.max_abs_error = sum.max_abs_error.cwiseMax(e.cwiseAbs());
    sum.torque_max = sum.torque_max.cwiseMax(tau.cwiseAbs());
    if (t >= sc.transient_end) {
      sum.max_abs_error_after_transient = sum.max_abs_error_after_transient.cwiseMax(e.cwiseAbs());
      square_after += e.cwiseAbs2();
      ++samples_after;
    }
    sum.steps = k + 1;
    if (observer) observer(k, in.q, in.qd, tau);
    if (k == steps) break;
    for (int j = 0; j < substeps; ++j) rk4_step(model, data, q, qd, tau, h_plant);
  }
  const double inf = std::numeric_limits<double>::infinity();
  if (!sum.stable) {
    sum.max_abs_error_after_transient.setConstant(inf);
    sum.rms_error_after_transient = Eigen::VectorXd::Constant(n, inf);
  } else {
    sum.rms_error_after_transient = samples_after > 0
                                        ? Eigen::VectorXd((square_after / samples_after).cwiseSqrt())
                                        : Eigen::VectorXd::Zero(n);
  }
  return sum;
}

}  // namespace ntvarm::experiments
