#include "ntvarm/experiments/section_6_5.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/dynamics/integrators.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm::experiments {
namespace {

std::string where(const std::string& what) { return "section 6.5: " + what; }

void desired(const Section65Scenario& sc, double t, Eigen::VectorXd& q, Eigen::VectorXd& qd,
             Eigen::VectorXd& qdd) {
  desired_motion(sc.path, sc.step_target, sc.frequency, t, q, qd, qdd);
}

void check(const Section65Scenario& sc) {
  if (!(std::isfinite(sc.duration) && sc.duration > 0.0))
    throw std::invalid_argument(where("duration must be > 0"));
  if (!(std::isfinite(sc.control_rate) && sc.control_rate > 0.0)) {
    throw std::invalid_argument(where("control_rate must be > 0"));
  }
  if (sc.plant_substeps < 1) throw std::invalid_argument(where("plant_substeps must be >= 1"));
  if (!(std::isfinite(sc.noise_amplitude) && sc.noise_amplitude >= 0.0)) {
    throw std::invalid_argument(where("noise_amplitude must be finite and >= 0"));
  }
  if (!(std::isfinite(sc.frequency) && sc.frequency >= 0.0) || !std::isfinite(sc.step_target)) {
    throw std::invalid_argument(where("frequency and step_target must be finite (frequency >= 0)"));
  }
  if (!(std::isfinite(sc.noise_sample_rate) && sc.noise_sample_rate > 0.0 &&
        sc.noise_sample_rate <= sc.control_rate * (1.0 + 1e-12))) {
    throw std::invalid_argument(where("noise_sample_rate must be in (0, control_rate]"));
  }
  if (!(sc.payload_mass_after > 0.0)) throw std::invalid_argument(where("payload_mass_after must be > 0"));
  if (!(sc.divergence_error > 0.0)) throw std::invalid_argument(where("divergence_error must be > 0"));
  if (sc.record_every < 1) throw std::invalid_argument(where("record_every must be >= 1"));
  if (std::isnan(sc.transient_end) || std::isnan(sc.payload_change_time)) {
    throw std::invalid_argument(where("transient_end and payload_change_time must not be NaN"));
  }
}

}  // namespace

const std::vector<double>& Section65Run::column(std::string_view column_name) const {
  const auto it = std::find(column_names.begin(), column_names.end(), column_name);
  if (it == column_names.end()) {
    throw std::out_of_range("Section65Run '" + name() + "': no column named '" + std::string(column_name) +
                            "'");
  }
  return columns[static_cast<std::size_t>(it - column_names.begin())];
}

std::string to_string(Section65Setting setting) {
  switch (setting) {
    case Section65Setting::literal:
      return "literal";
    case Section65Setting::reproducing:
      return "reproducing";
    case Section65Setting::normalized_500hz:
      return "normalized_500hz";
  }
  throw std::invalid_argument(where("unknown Section65Setting value"));
}

Section65Run simulate_section_6_5(const Section65Scenario& sc) {
  check(sc);
  Model model = builtin_robot("thesis2link");
  Data data(model);
  const Model heavy = thesis_two_link(0.7, 0.5, 10.0, sc.payload_mass_after);
  const Eigen::Index n = static_cast<Eigen::Index>(model.dof());
  PerformanceAdaptive controller(model, sc.controller);

  Section65Run run;
  run.scenario = sc;
  run.column_names = {"time"};
  for (const char* base : {"q_", "q_desired_", "error_", "tau_", "q_measured_"}) {
    for (Eigen::Index i = 0; i < n; ++i) run.column_names.push_back(base + std::to_string(i));
  }
  run.column_names.push_back("A_norm");
  run.columns.assign(run.column_names.size(), {});

  std::mt19937_64 rng(sc.seed);
  std::uniform_real_distribution<double> noise(-sc.noise_amplitude, sc.noise_amplitude);
  const double h = 1.0 / sc.control_rate;
  const double h_plant = h / sc.plant_substeps;
  const auto steps = static_cast<long>(std::llround(sc.duration * sc.control_rate));
  const long noise_hold =
      std::max(1L, static_cast<long>(std::llround(sc.control_rate / sc.noise_sample_rate)));
  Eigen::VectorXd noise_q = Eigen::VectorXd::Zero(n), noise_qd = Eigen::VectorXd::Zero(n);

  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), qd = Eigen::VectorXd::Zero(n);  // "all initial values 0"
  ControlInput in;
  in.q_desired.resize(n);
  in.qd_desired.resize(n);
  in.qdd_desired.resize(n);
  in.q = q;
  in.qd = qd;
  controller.reset(in, true);

  Section65Summary& sum = run.summary;
  sum.max_abs_error_after_transient = Eigen::VectorXd::Zero(n);
  sum.max_abs_error = Eigen::VectorXd::Zero(n);
  sum.torque_max = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd torque_square = Eigen::VectorXd::Zero(n), torque_square_after = Eigen::VectorXd::Zero(n);
  long samples = 0, samples_after = 0;
  bool payload_changed = false;
  sum.stable = true;

  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    if (!payload_changed && t >= sc.payload_change_time) {
      model = heavy;  // same structure, so data stays valid
      payload_changed = true;
    }
    desired(sc, t, in.q_desired, in.qd_desired, in.qdd_desired);
    in.time = t;
    in.dt = k == 0 ? 0.0 : h;
    in.q = q;
    in.qd = qd;
    if (sc.noise_amplitude > 0.0) {
      if (k % noise_hold == 0) {
        for (Eigen::Index i = 0; i < n; ++i) noise_q(i) = noise(rng);
        for (Eigen::Index i = 0; i < n; ++i) noise_qd(i) = noise(rng);
      }
      in.q += noise_q;
      in.qd += noise_qd;
    }
    const Eigen::VectorXd e = q - in.q_desired;
    if (!q.allFinite() || !qd.allFinite() || e.cwiseAbs().maxCoeff() > sc.divergence_error) {
      sum.stable = false;
      sum.divergence_time = t;
      break;
    }
    Eigen::VectorXd tau;
    try {
      tau = controller.update(in);
    } catch (const std::runtime_error&) {  // the adaptive matrix overflowed
      sum.stable = false;
      sum.divergence_time = t;
      break;
    }
    if (!tau.allFinite()) {
      sum.stable = false;
      sum.divergence_time = t;
      break;
    }

    sum.max_abs_error = sum.max_abs_error.cwiseMax(e.cwiseAbs());
    sum.torque_max = sum.torque_max.cwiseMax(tau.cwiseAbs());
    torque_square += tau.cwiseAbs2();
    ++samples;
    if (t >= sc.transient_end) {
      sum.max_abs_error_after_transient = sum.max_abs_error_after_transient.cwiseMax(e.cwiseAbs());
      torque_square_after += tau.cwiseAbs2();
      ++samples_after;
    }
    if (k % static_cast<long>(sc.record_every) == 0) {
      std::size_t c = 0;
      run.columns[c++].push_back(t);
      for (Eigen::Index i = 0; i < n; ++i) run.columns[c++].push_back(q(i));
      for (Eigen::Index i = 0; i < n; ++i) run.columns[c++].push_back(in.q_desired(i));
      for (Eigen::Index i = 0; i < n; ++i) run.columns[c++].push_back(e(i));
      for (Eigen::Index i = 0; i < n; ++i) run.columns[c++].push_back(tau(i));
      for (Eigen::Index i = 0; i < n; ++i) run.columns[c++].push_back(in.q(i));
      run.columns[c++].push_back(controller.adaptive_matrix().norm());
    }
    if (k == steps) break;
    for (int j = 0; j < sc.plant_substeps; ++j) rk4_step(model, data, q, qd, tau, h_plant);
  }

  sum.torque_rms =
      samples > 0 ? Eigen::VectorXd((torque_square / samples).cwiseSqrt()) : Eigen::VectorXd::Zero(n);
  sum.torque_rms_after_transient = samples_after > 0
                                       ? Eigen::VectorXd((torque_square_after / samples_after).cwiseSqrt())
                                       : Eigen::VectorXd::Zero(n);
  sum.final_adaptive_norm = controller.adaptive_matrix().norm();
  if (!sum.stable) {
    // A run that ended early has no valid after-transient figure.
    sum.max_abs_error_after_transient.setConstant(std::numeric_limits<double>::infinity());
  }
  return run;
}

// The stated setting of Section 6.5.1: K = 30 I, Lambda = 20 I, alpha_g = 0.0025, sigma = |q'|.
PerformanceAdaptiveParams section_6_5_step_controller(double inverse_alpha, double k_gain) {
  PerformanceAdaptiveParams p;
  p.K = k_gain * Eigen::MatrixXd::Identity(2, 2);
  p.Lambda = 20.0 * Eigen::MatrixXd::Identity(2, 2);
  p.alpha_m = p.alpha_v = AdaptationWeight::constant(1.0 / inverse_alpha);
  p.alpha_g = AdaptationWeight::constant(0.0025);
  p.sigma_0 = 0.0;
  p.sigma_1 = 1.0;
  return p;
}

// 6.5.3-6.5.5: alpha_m = alpha_v = 0.1 + 100 exp(-t/0.1), 1/alpha_g = 400.
PerformanceAdaptiveParams section_6_5_tracking_controller(double sigma_0) {
  PerformanceAdaptiveParams p = section_6_5_step_controller(1.0, 30.0);
  p.alpha_m = p.alpha_v = AdaptationWeight{0.1, 100.0, 0.1};
  p.sigma_0 = sigma_0;
  return p;
}

std::vector<Section65Scenario> section_6_5_scenarios(Section65Setting setting) {
  std::vector<Section65Scenario> all;
  const std::string suffix = " [" + to_string(setting) + "]";
  auto add = [&](Section65Scenario sc) {
    sc.name += suffix;
    all.push_back(std::move(sc));
  };
  for (double inv : {10.0, 2.0, 1.0, 0.5, 0.1}) {
    Section65Scenario sc;
    sc.section = "6.5.1";
    sc.name = "6.5.1 step 1/alpha_m=1/alpha_v=" + std::to_string(inv).substr(0, 4);
    sc.controller = section_6_5_step_controller(inv, 30.0);
    sc.path = DesiredPath::step;
    sc.duration = 3.0;
    sc.transient_end = 1.0;
    add(sc);
  }
  for (double k : {10.0, 30.0, 60.0, 100.0}) {
    Section65Scenario sc;
    sc.section = "6.5.2";
    sc.name = "6.5.2 step K=" + std::to_string(static_cast<int>(k)) + "I";
    // The thesis repeats 6.5.1 "with the same initial values" and does not restate alpha_m, alpha_v.
    // 1/alpha = 0.5 is chosen by us because it is the member of the 6.5.1 family that gives the stated
    // result at 500 Hz (K = 10 unstable, error falling with K); with 1/alpha >= 1 every K diverges there,
    // with 0.1 every K converges (K = 10 worst). The stability maps show the K family at the thesis's own
    // values of 1/alpha.
    sc.controller = section_6_5_step_controller(0.5, k);
    sc.deviation = "alpha_m = alpha_v not stated in 6.5.2: 1/alpha = 0.5 chosen by us (it passes at 500 Hz)";
    sc.path = DesiredPath::step;
    sc.duration = 3.0;
    sc.transient_end = 1.0;
    add(sc);
  }
  for (double f : {0.5, 2.0}) {
    Section65Scenario sc;
    sc.section = "6.5.3";
    sc.name = std::string("6.5.3 tracking 1+sin(2 pi f t) f=") + (f == 0.5 ? "0.5" : "2");
    sc.controller = section_6_5_tracking_controller(0.0);
    sc.path = DesiredPath::sine;
    sc.frequency = f;
    sc.duration = 6.0;
    add(sc);
  }
  {
    Section65Scenario sc;
    sc.section = "6.5.4";
    sc.name = "6.5.4 payload m2 5->10 kg at 2 s, f=0.5";
    sc.controller = section_6_5_tracking_controller(0.0);
    sc.path = DesiredPath::sine;
    sc.frequency = 0.5;
    sc.duration = 6.0;
    sc.payload_change_time = 2.0;  // "at the beginning of the third second"
    add(sc);
  }
  for (double f : {0.5, 2.0}) {
    Section65Scenario sc;
    sc.section = "6.5.5";
    sc.name = std::string("6.5.5 noise +-0.1, 1-cos(f pi t) f=") + (f == 0.5 ? "0.5" : "2");
    sc.controller = section_6_5_tracking_controller(0.001);
    sc.path = DesiredPath::one_minus_cosine;
    sc.frequency = f;
    sc.duration = 8.0;
    sc.noise_amplitude = 0.1;
    sc.seed = f == 0.5 ? 65051 : 65052;
    add(sc);
  }
  auto note = [](Section65Scenario& sc, const std::string& what) {
    sc.deviation = sc.deviation.empty() ? what : sc.deviation + "; " + what;
  };
  for (Section65Scenario& sc : all) {
    if (setting == Section65Setting::reproducing) {
      // The adaptive loop's frequency sqrt(|zeta|^2/(alpha m)) reaches ~10^3 rad/s in the step transient
      // and during fast tracking: 500 Hz (h omega ~ 2) cannot hold it, 2 kHz fails only for 1/alpha = 10,
      // 5 kHz holds every scenario. The noise stays drawn at 500 Hz (noise_sample_rate).
      sc.control_rate = 5000.0;
      note(sc, "control rate 5 kHz instead of 500 Hz");
    } else if (setting == Section65Setting::normalized_500hz) {
      sc.controller.zeta_reference = 100.0;
      note(sc, "gradient of (6.13) normalized by 1 + |zeta|^2/100^2");
    }
  }
  return all;
}

std::vector<Section65Run> run_section_6_5(Section65Setting setting, const std::string& only_section) {
  std::vector<Section65Run> runs;
  for (const Section65Scenario& sc : section_6_5_scenarios(setting)) {
    if (only_section.empty() || sc.section == only_section) runs.push_back(simulate_section_6_5(sc));
  }
  if (runs.empty()) throw std::invalid_argument(where("no scenario in subsection '" + only_section + "'"));
  return runs;
}

}  // namespace ntvarm::experiments
