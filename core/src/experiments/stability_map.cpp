#include "ntvarm/experiments/stability_map.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>

#include "ntvarm/control/performance_adaptive.hpp"
#include "ntvarm/control/robot_mrac.hpp"
#include "ntvarm/control/self_tuning_computed_torque.hpp"
#include "ntvarm/control/slotine_li.hpp"
#include "ntvarm/estimation/recursive_least_squares.hpp"
#include "ntvarm/estimation/self_tuning_estimator.hpp"
#include "ntvarm/experiments/robot_loop.hpp"
#include "ntvarm/experiments/section_6_5.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm::experiments {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStep = 0.25 * 3.14159265358979323846;  // the 45 degree step of 6.5.1

double worst(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.maxCoeff(); }

// Folds one run into the subject's figures.
struct Tally {
  ClaimCheck check;
  Tally() {
    check.holds = true;
    check.figure = 0.0;
    check.whole_run_figure = 0.0;
  }
  void add(const RobotLoopSummary& s) {
    check.figure = std::max(check.figure, s.stable ? worst(s.max_abs_error_after_transient) : kInf);
    check.whole_run_figure = std::max(check.whole_run_figure, s.stable ? worst(s.max_abs_error) : kInf);
    if (!s.stable && !(s.divergence_time >= check.earliest_divergence))
      check.earliest_divergence = s.divergence_time;
  }
};

RobotLoopScenario base(const MapPoint& p, DesiredPath path, double frequency, double duration,
                       double transient_end) {
  if (!(std::isfinite(p.rate) && p.rate > 0.0))
    throw std::invalid_argument("stability map: rate must be > 0");
  RobotLoopScenario s;
  s.path = path;
  s.frequency = frequency;
  s.step_target = kStep;
  s.duration = duration;
  s.transient_end = transient_end;
  s.control_rate = p.rate;
  s.state_delay_steps = p.state_delay_steps;
  return s;
}

RobotLoopSummary run_adaptive(const RobotLoopScenario& s, PerformanceAdaptiveParams params,
                              AdaptiveLawIntegration integration) {
  params.integration = integration;
  PerformanceAdaptive c(2, params);
  return simulate_robot_loop(s, c);
}

ClaimCheck step_family(const MapPoint& p) {
  Tally t;
  std::vector<double> family = {10.0, 2.0, 1.0, 0.5, 0.1};
  if (p.inverse_alpha) family = {*p.inverse_alpha};
  for (double inv : family) {
    const RobotLoopScenario s = base(p, DesiredPath::step, 0.0, 3.0, 1.0);
    t.add(run_adaptive(s, section_6_5_step_controller(inv, 30.0), p.integration));
  }
  t.check.holds = t.check.figure < kStep;
  return t.check;
}

ClaimCheck gain_family(const MapPoint& p) {
  const double inv = p.inverse_alpha.value_or(0.5);
  const RobotLoopScenario s = base(p, DesiredPath::step, 0.0, 3.0, 1.0);
  std::vector<RobotLoopSummary> runs;
  for (double k : {10.0, 30.0, 60.0, 100.0})
    runs.push_back(run_adaptive(s, section_6_5_step_controller(inv, k), p.integration));
  Tally t;
  for (std::size_t i = 1; i < runs.size(); ++i) t.add(runs[i]);
  if (!runs[0].stable && !(runs[0].divergence_time >= t.check.earliest_divergence))
    t.check.earliest_divergence = runs[0].divergence_time;
  const auto max_e = [&](std::size_t i) {
    return runs[i].stable ? worst(runs[i].max_abs_error_after_transient) : kInf;
  };
  const auto rms_e = [&](std::size_t i) {
    return runs[i].stable ? worst(runs[i].rms_error_after_transient) : kInf;
  };
  // K = 30..100 stable, K = 10 worse than K = 100, K = 30 worse than K = 60 (the experiment's claims).
  t.check.holds = t.check.figure < kStep && max_e(0) > max_e(3) && rms_e(1) > rms_e(2);
  return t.check;
}

ClaimCheck tracking(const MapPoint& p) {
  Tally t;
  std::vector<double> speeds = {0.5, 2.0};
  if (p.frequency) speeds = {*p.frequency};
  for (double f : speeds) {
    const RobotLoopScenario s = base(p, DesiredPath::sine, f, 6.0, 2.0);
    t.add(run_adaptive(s, section_6_5_tracking_controller(0.0), p.integration));
  }
  t.check.holds = t.check.figure < 0.1;
  return t.check;
}

ClaimCheck payload(const MapPoint& p) {
  RobotLoopScenario s = base(p, DesiredPath::sine, 0.5, 6.0, 2.0);
  const RobotLoopSummary constant = run_adaptive(s, section_6_5_tracking_controller(0.0), p.integration);
  s.payload_change_time = 2.0;  // "at the beginning of the third second"
  s.payload_mass_after = 10.0;
  const RobotLoopSummary changed = run_adaptive(s, section_6_5_tracking_controller(0.0), p.integration);
  Tally t;
  t.add(changed);
  const double without = constant.stable ? worst(constant.max_abs_error_after_transient) : kInf;
  t.check.holds = t.check.figure < 0.1 && t.check.figure > without;
  return t.check;
}

ClaimCheck noise(const MapPoint& p) {
  Tally t;
  for (double f : {0.5, 2.0}) {
    RobotLoopScenario s = base(p, DesiredPath::one_minus_cosine, f, 8.0, 2.0);
    s.noise_amplitude = 0.1;
    s.seed = f == 0.5 ? 65051 : 65052;
    t.add(run_adaptive(s, section_6_5_tracking_controller(0.001), p.integration));
  }
  t.check.holds = t.check.figure < 1.0;
  return t.check;
}

ClaimCheck robot_mrac(const MapPoint& p) {
  const RobotLoopScenario s = base(p, DesiredPath::one_minus_cosine, 1.0, 10.0, 0.0);
  RobotMracParams params;  // the defaults are Section 5.3's setting
  params.integration = p.integration;
  RobotMrac c(2, params);
  Tally t;
  t.add(simulate_robot_loop(s, c));
  t.check.holds = t.check.figure <= 0.25;
  return t.check;
}

ClaimCheck slotine_li(const MapPoint& p) {
  const RobotLoopScenario s = base(p, DesiredPath::sine, 0.5, 6.0, 2.0);
  SlotineLiParams params;
  params.integration = p.integration;
  SlotineLi c(builtin_robot("thesis2link"), params);
  Tally t;
  t.add(simulate_robot_loop(s, c));
  t.check.holds = t.check.figure < 1.0;  // the league's "stable" (tools/ntv/verb_compare.cpp)
  return t.check;
}

// The estimator node's defaults (estimator_node.hpp) and experiments/7.5/stct.yaml: planar [Izz, m, mcx,
// mcy] of link 2 from 0, RLS with directional forgetting 0.999 per step and excitation threshold 100, filter
// pole 10 1/s, an estimate every 10 steps, applied 1 step after its stamp when valid (full rank).
ClaimCheck self_tuning(const MapPoint& p) {
  const Model model = builtin_robot("thesis2link");
  RobotLoopScenario s = base(p, DesiredPath::one_minus_cosine, 0.5, 8.0, 3.0);
  SelfTuningComputedTorqueParams cp;
  cp.kv = Eigen::VectorXd::Constant(1, 40.0);
  cp.kp = Eigen::VectorXd::Constant(1, 400.0);
  cp.unknown_links = {1};
  cp.initial_unknown_parameters = Eigen::VectorXd::Zero(10);
  SelfTuningComputedTorque controller(model, cp);
  const int every = 10, latency = 1;
  RecursiveLeastSquaresOptions ro;
  ro.forgetting = std::pow(0.999, every);
  ro.mode = Forgetting::Directional;
  ro.excitation_threshold = 100.0;
  SelfTuningEstimatorOptions so;
  so.filter = {10.0, 1.0 / p.rate, {1}};
  so.decimation = every;
  SelfTuningEstimator estimator(model, so, ParameterSelection::planar(1),
                                std::make_unique<RecursiveLeastSquares>(Eigen::VectorXd::Zero(4), ro));
  std::deque<std::pair<long, Eigen::VectorXd>> queued;  // (step it applies from, parameters)
  const RobotLoopObserver observer = [&](long k, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                         const Eigen::VectorXd& tau) {
    estimator.add_sample(q, qd, tau);
    if (k % every == 0) {
      estimator.flush();
      const ParameterEstimator& e = estimator.estimator();
      const Eigen::VectorXd parameters = estimator.parameters();
      if (e.updates() > 0 && e.rank() == 4 && parameters.allFinite())
        queued.emplace_back(k + latency, parameters);
    }
    while (!queued.empty() && queued.front().first <= k + 1) {
      controller.set_parameters(queued.front().second);
      queued.pop_front();
    }
  };
  const RobotLoopSummary r = simulate_robot_loop(s, controller, observer);
  ClaimCheck c;
  c.earliest_divergence = r.stable ? std::numeric_limits<double>::quiet_NaN() : r.divergence_time;
  const Eigen::VectorXd z = estimator.estimate();
  const double estimate_error =
      std::max(std::abs(z(1) - 5.0) / 5.0, std::abs(z(2) - 2.5) / 2.5);  // m2 = 5, m2 c2x = 5 x 0.5
  const double e2 = r.stable ? r.max_abs_error_after_transient(1) : kInf;
  c.figure = std::isfinite(estimate_error) ? std::max(estimate_error / 0.01, e2 / 1e-3) : kInf;
  c.whole_run_figure = r.stable ? r.max_abs_error(1) : kInf;
  c.holds = c.figure <= 1.0;
  return c;
}

}  // namespace

const std::vector<MapSubject>& map_subjects() {
  static const std::vector<MapSubject> all = {
      {"6.5.1", "every step of 1/alpha in {10, 2, 1, 0.5, 0.1} below the 45 degree step after 1 s", 500.0,
       "implied (6.4)", true},
      {"6.5.2", "K = 10 worse than K = 100, K = 30 worse than K = 60, K >= 30 stable (1/alpha = 0.5)", 500.0,
       "implied (6.4)", true},
      {"6.5.3", "|e| < 0.1 rad after 2 s at f = 0.5 and f = 2", 500.0, "stated (6.5.3)", true},
      {"6.5.4", "|e| < 0.1 rad after 2 s with m2 5 -> 10 kg at t = 2 s, and above the constant load", 500.0,
       "stated (6.5.4: as 6.5.3)", true},
      {"6.5.5", "|e| < 1 rad after 2 s with noise +-0.1 at f = 0.5 and f = 2", 500.0, "stated (6.5.5)", true},
      {"7.5", "m2, m2 c2x within 1 % at 8 s and |e2| < 1e-3 rad after 3 s", 0.0, "none", false},
      {"robot_mrac", "5.3 task 1: |e| <= 0.25 rad over the 10 s task", 0.0, "none", true},
      {"slotine_li", "league slow path: stable, |e| < 1 rad after 2 s (the league's criterion)", 0.0,
       "none (no thesis experiment)", true},
  };
  return all;
}

const MapSubject& map_subject(const std::string& id) {
  for (const MapSubject& s : map_subjects()) {
    if (s.id == id) return s;
  }
  std::string known;
  for (const MapSubject& s : map_subjects()) known += (known.empty() ? "" : ", ") + s.id;
  throw std::invalid_argument("stability map: unknown subject '" + id + "' (known: " + known + ")");
}

ClaimCheck check_claim(const std::string& subject, const MapPoint& point) {
  map_subject(subject);
  if (subject == "6.5.1") return step_family(point);
  if (subject == "6.5.2") return gain_family(point);
  if (subject == "6.5.3") return tracking(point);
  if (subject == "6.5.4") return payload(point);
  if (subject == "6.5.5") return noise(point);
  if (subject == "7.5") return self_tuning(point);
  if (subject == "robot_mrac") return robot_mrac(point);
  return slotine_li(point);
}

std::vector<double> log_rate_grid(double low, double high, int per_octave) {
  if (!(low > 0.0 && high >= low && per_octave >= 1))
    throw std::invalid_argument("log_rate_grid: needs 0 < low <= high and per_octave >= 1");
  std::vector<double> rates;
  for (int i = 0;; ++i) {
    const double r = low * std::pow(2.0, static_cast<double>(i) / per_octave);
    if (r > high * (1.0 - 1e-9)) break;
    rates.push_back(std::round(r));
  }
  rates.push_back(high);
  return rates;
}

RateScan scan_rates(const std::string& subject, AdaptiveLawIntegration integration,
                    const std::vector<double>& rates, int state_delay_steps) {
  RateScan scan;
  scan.subject = subject;
  scan.integration = integration;
  scan.rates = rates;
  for (double r : rates) {
    MapPoint p;
    p.rate = r;
    p.integration = integration;
    p.state_delay_steps = state_delay_steps;
    scan.checks.push_back(check_claim(subject, p));
  }
  scan.minimum_rate = minimum_rate(rates, scan.checks, &scan.holds_below_minimum);
  return scan;
}

double minimum_rate(const std::vector<double>& rates, const std::vector<ClaimCheck>& checks,
                    bool* holds_below_minimum) {
  if (rates.size() != checks.size()) throw std::invalid_argument("minimum_rate: one check per rate");
  double minimum = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = rates.size(); i-- > 0;) {
    if (!checks[i].holds) break;
    minimum = rates[i];
  }
  bool below = false;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (checks[i].holds && !(rates[i] >= minimum)) below = true;
  }
  if (holds_below_minimum != nullptr) *holds_below_minimum = below;
  return minimum;
}

namespace {

StabilityMap grid(const std::string& subject, const std::string& y_name, const std::vector<double>& rates,
                  const std::vector<double>& ys, AdaptiveLawIntegration integration,
                  const std::function<MapPoint(double rate, double y)>& point) {
  StabilityMap m;
  m.subject = subject;
  m.y_name = y_name;
  m.integration = integration;
  m.rates = rates;
  m.ys = ys;
  m.thesis_rate = map_subject(subject).thesis_rate;
  for (double y : ys) {
    std::vector<ClaimCheck> row;
    for (double r : rates) row.push_back(check_claim(subject, point(r, y)));
    m.cells.push_back(std::move(row));
  }
  return m;
}

}  // namespace

StabilityMap map_rate_inverse_alpha(const std::string& subject, const std::vector<double>& rates,
                                    const std::vector<double>& inverse_alphas,
                                    AdaptiveLawIntegration integration) {
  if (subject != "6.5.1" && subject != "6.5.2")
    throw std::invalid_argument("map_rate_inverse_alpha: subject 6.5.1 or 6.5.2");
  StabilityMap m =
      grid(subject, "1/alpha_m = 1/alpha_v", rates, inverse_alphas, integration, [&](double r, double y) {
        MapPoint p;
        p.rate = r;
        p.integration = integration;
        p.inverse_alpha = y;
        return p;
      });
  m.thesis_ys = subject == "6.5.1" ? std::vector<double>{10.0, 2.0, 1.0, 0.5, 0.1} : std::vector<double>{};
  return m;
}

StabilityMap map_rate_frequency(const std::vector<double>& rates, const std::vector<double>& frequencies,
                                AdaptiveLawIntegration integration) {
  StabilityMap m = grid("6.5.3", "f [Hz] of q_d = 1 + sin(2 pi f t)", rates, frequencies, integration,
                        [&](double r, double y) {
                          MapPoint p;
                          p.rate = r;
                          p.integration = integration;
                          p.frequency = y;
                          return p;
                        });
  m.thesis_ys = {0.5, 2.0};
  return m;
}

StabilityMap map_rate_delay(const std::string& subject, const std::vector<double>& rates,
                            const std::vector<int>& delays, AdaptiveLawIntegration integration) {
  std::vector<double> ys(delays.begin(), delays.end());
  StabilityMap m =
      grid(subject, "state delay [control steps]", rates, ys, integration, [&](double r, double y) {
        MapPoint p;
        p.rate = r;
        p.integration = integration;
        p.state_delay_steps = static_cast<int>(y);
        return p;
      });
  m.thesis_ys = {0.0};
  return m;
}

}  // namespace ntvarm::experiments
