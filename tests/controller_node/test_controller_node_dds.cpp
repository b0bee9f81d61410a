// controller_node over DDS, as a child process, against plant_node (lockstep, thesis2link) or against this
// test playing the plant. Each test has its own domain id (test_domain_id() + an offset).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/matched_endpoints.hpp"
#include "../support/realtime_privilege.hpp"
#include "child_process.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/model/model.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::test {
namespace {

namespace tp = ntvarm::transport;
using std::chrono::milliseconds;
using std::chrono::seconds;

// One domain slot per test: a domain no other test process holds (transport::test_domain_id).
int domain_for(int offset) { return transport::test_domain_id(offset); }

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ntvarm_ctrlnode_" + std::to_string(getpid()) + "_" + name))
      .string();
}

struct CommandRow {
  std::uint64_t step = 0;
  std::string controller;
  std::uint32_t flags = 0;
  std::vector<double> tau, q;  // q: the measured position the command answered
};

std::vector<CommandRow> read_command_log(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<CommandRow> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string field;
    CommandRow r;
    std::getline(s, field, ',');
    r.step = std::stoull(field);
    std::getline(s, field, ',');  // sim_time
    std::getline(s, r.controller, ',');
    std::getline(s, field, ',');
    r.flags = static_cast<std::uint32_t>(std::stoul(field));
    std::vector<double> values;
    while (std::getline(s, field, ',')) values.push_back(field.empty() ? std::nan("") : std::stod(field));
    const std::size_t n = values.size() / 2;  // tau0..tau{n-1}, q0..q{n-1}
    r.tau.assign(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n));
    r.q.assign(values.begin() + static_cast<std::ptrdiff_t>(n), values.end());
    rows.push_back(std::move(r));
  }
  return rows;
}

// A JSON number array field "key": [a, b] of the plant's summary.
std::vector<double> json_array(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\":\\s*\\[([^\\]]*)\\]");
  std::smatch m;
  std::vector<double> out;
  if (!std::regex_search(json, m, re)) return out;
  std::stringstream s(m[1].str());
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(std::stod(item));
  return out;
}

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\":\\s*([-0-9.eE+]+)");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::stod(m[1].str()) : std::nan("");
}

struct RunResult {
  std::vector<CommandRow> commands;
  std::string plant_summary, node_stdout, node_stderr, plant_stderr;
  int plant_exit = -1, node_exit = -1;
};

// plant_node and controller_node on thesis2link, in lockstep unless mode says realtime; the trajectory
// 1 + sin(pi t) (f = 0.5 of Section 6.5), the arm starting on it (q = 1, q' = pi).
RunResult run_with_plant(int domain, const std::string& name, const std::string& config_yaml, double duration,
                         std::vector<std::string> extra_node_args = {}, const std::string& mode = "lockstep",
                         const std::vector<std::string>& extra_plant_args = {}) {
  const std::string config = temp_path(name + ".yaml"), log = temp_path(name + ".csv"),
                    summary = temp_path(name + ".summary.json");
  std::ofstream(config) << config_yaml;
  std::vector<std::string> node_args = {NTVARM_CONTROLLER_NODE_BIN,
                                        "--name",
                                        "ctrl",
                                        "--config",
                                        config,
                                        "--log-commands",
                                        log,
                                        "--log-level",
                                        "warn",
                                        "--mode",
                                        mode};
  node_args.insert(node_args.end(), extra_node_args.begin(), extra_node_args.end());
  ChildProcess node(node_args, domain, temp_path(name + ".node"));
  const std::string qd0 = std::to_string(std::numbers::pi);
  std::vector<std::string> plant_args = {
      NTVARM_PLANT_NODE_BIN, "--robot", "thesis2link", "--mode", mode, "--dt", "0.001", "--duration",
      std::to_string(duration), "--q0", "1,1", "--qd0", qd0 + "," + qd0, "--source", "ctrl",
      // The loop's peer by name, as the launcher names it.
      "--peers", "ctrl", "--state-readers", "ctrl", "--command-writers", "ctrl", "--lockstep-timeout", "5",
      "--summary", summary, "--log-level", "warn"};
  plant_args.insert(plant_args.end(), extra_plant_args.begin(), extra_plant_args.end());
  ChildProcess plant(plant_args, domain, temp_path(name + ".plant"));
  RunResult r;
  r.plant_exit = plant.wait_for(seconds(90)).value_or(-1);
  r.node_exit = node.wait_for(seconds(10)).value_or(-1);
  r.plant_summary = read_text(summary);
  r.node_stdout = node.out();
  r.node_stderr = node.err();
  r.plant_stderr = plant.err();
  r.commands = read_command_log(log);
  for (const auto& p : {config, log, summary}) std::filesystem::remove(p);
  return r;
}

double torque_step(const CommandRow& a, const CommandRow& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.tau.size(); ++i) d = std::max(d, std::abs(b.tau[i] - a.tau[i]));
  return d;
}

struct StepFigures {
  double at_switch = 0.0, elsewhere = 0.0;
};

// Largest step-to-step torque change (max over joints) within [k_s, k_s + blend] of any switch, and over
// every other step.
StepFigures torque_steps(const std::vector<CommandRow>& rows, const std::vector<std::uint64_t>& switches,
                         std::uint64_t blend) {
  StepFigures f;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::uint64_t k = rows[i].step;
    bool in_window = false;
    for (std::uint64_t s : switches) in_window = in_window || (k >= s && k <= s + blend);
    double& target = in_window ? f.at_switch : f.elsewhere;
    target = std::max(target, torque_step(rows[i - 1], rows[i]));
  }
  return f;
}

std::string switching_config(std::uint32_t blend) {
  return "controllers:\n"
         "  - {name: pd, type: pd_gravity, params: {damp_velocity_error: 1}}\n"
         "  - {name: adaptive, type: performance_adaptive}\n"
         "  - {name: slotine, type: slotine_li}\n"
         "active: pd\n"
         "trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n"
         "switches:\n"
         "  - {controller: adaptive, at_step: 1000, blend_steps: " +
         std::to_string(blend) +
         "}\n"
         "  - {controller: slotine, at_step: 2000, blend_steps: " +
         std::to_string(blend) + "}\n";
}

void expect_clean_run(const RunResult& r, std::uint64_t steps) {
  EXPECT_EQ(r.plant_exit, 0) << r.plant_stderr;
  EXPECT_EQ(r.node_exit, 0) << r.node_stderr;
  // One command per plant step (plus the state after the last step), all applied: lockstep held.
  ASSERT_GE(r.commands.size(), steps) << r.node_stderr;
  EXPECT_EQ(json_number(r.plant_summary, "commands_applied"), static_cast<double>(steps)) << r.plant_summary;
  EXPECT_EQ(json_number(r.plant_summary, "missed_periods"), 0.0) << r.plant_summary;
  for (std::size_t i = 0; i < r.commands.size(); ++i) ASSERT_EQ(r.commands[i].step, i);
}

// Realtime: the controller answers states in DDS's receive thread once running (the first one in its own
// thread, which waits for the plant's reader). Whatever the machine does to the timing, each state it takes
// is answered exactly once, in step order, and nearly all of them by the receive thread (the node's thread
// takes only what arrives while it holds the lock).
// The realtime loop as bench_loop --full runs it: the controller answers each state in its receive thread,
// the plant takes the commands in its own and writes the state below the controller's priority (when the
// machine grants real-time priorities; the threads are used either way).
TEST(ControllerNodeDds, RealtimeAnswersEachStateOnceFromTheReceiveThread) {
  const RunResult r = run_with_plant(domain_for(6), "realtime",
                                     "controllers:\n"
                                     "  - {name: pd, type: pd_gravity}\n"
                                     "active: pd\n"
                                     "trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n",
                                     2.0, {"--realtime-priority", "70"}, "realtime",
                                     {"--realtime-priority", "72", "--state-write-priority", "69"});
  EXPECT_EQ(r.plant_exit, 0) << r.plant_stderr;
  EXPECT_EQ(r.node_exit, 0) << r.node_stderr;
  const double states = json_number(r.node_stdout, "states");
  EXPECT_GT(states, 1000.0) << r.node_stdout;  // 2000 steps at 1 kHz
  EXPECT_EQ(json_number(r.node_stdout, "commands"), states) << r.node_stdout;
  EXPECT_EQ(json_number(r.node_stdout, "failed_writes"), 0.0) << r.node_stdout;
  EXPECT_GT(json_number(r.node_stdout, "receive_thread_states"), 0.9 * states) << r.node_stdout;
  ASSERT_EQ(r.commands.size(), static_cast<std::size_t>(states));
  for (std::size_t i = 1; i < r.commands.size(); ++i) ASSERT_GT(r.commands[i].step, r.commands[i - 1].step);
  const double applied = json_number(r.plant_summary, "commands_applied");
  EXPECT_GT(applied, 0.9 * states) << r.plant_summary;
  // The plant's stepping thread holds the command lock from a period's end until it writes the next state, so
  // it takes a command only when that command came after its own period had ended (commands of one source
  // arrive in step order): at most one per such period. Nearly all came through the receive thread, as the
  // controller's states do.
  const double receive_thread = json_number(r.plant_summary, "receive_thread_commands");
  EXPECT_LE(applied - receive_thread, json_number(r.plant_summary, "answers_after_period_end"))
      << r.plant_summary;
  EXPECT_GT(receive_thread, 0.9 * applied) << r.plant_summary;
  if (const std::string refused = ntvarm::testing::fifo_refused(72); !refused.empty())
    GTEST_SKIP() << refused;
  EXPECT_EQ(json_number(r.plant_summary, "fifo_priority"), 72.0) << r.plant_summary;
  EXPECT_EQ(json_number(r.plant_summary, "state_write_priority"), 69) << r.plant_summary;
}

// The thesis arm of Appendix A (point masses m1 = 10, m2 = 5 kg at l1 = 0.7, l2 = 0.5 m, g = 9.8) in closed
// form, for the Lyapunov function of the switching run; nothing here comes from the project's dynamics.
struct AppendixA {
  static constexpr double l1 = 0.7, m2 = 5.0, l2 = 0.5, g = 9.8;
  // M(q) (A.1); it depends on q2 only.
  static Eigen::Matrix2d inertia(double q2) {
    const double c = std::cos(q2);
    Eigen::Matrix2d m;
    m << 15.0 * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c, m2 * l2 * l2 + m2 * l1 * l2 * c,
        m2 * l2 * l2 + m2 * l1 * l2 * c, m2 * l2 * l2;
    return m;
  }
  // Slotine-Li's regressor Y(q, q', v_r, a_r) with Y p = M a_r + V v_r + G (the skew-consistent V), on the
  // parameters a planar arm excites, per link [Izz, m, m cx, m cy] about its joint (x along the link; the
  // norm |Y^T s| is the same in any link frame rotated about z).
  static Eigen::Matrix<double, 2, 8> regressor(const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                               const Eigen::Vector2d& v, const Eigen::Vector2d& a) {
    const double c1 = std::cos(q(0)), s1 = std::sin(q(0)), c2 = std::cos(q(1)), s2 = std::sin(q(1)),
                 c12 = std::cos(q(0) + q(1)), s12 = std::sin(q(0) + q(1));
    const double coriolis = qd(1) * v(0) + (qd(0) + qd(1)) * v(1);  // row 1 of V v_r over -h
    Eigen::Matrix<double, 2, 8> y;
    y << a(0), 0.0, g * c1, -g * s1, a(0) + a(1), l1 * l1 * a(0) + g * l1 * c1,
        l1 * c2 * (2.0 * a(0) + a(1)) - l1 * s2 * coriolis + g * c12,
        -l1 * s2 * (2.0 * a(0) + a(1)) - l1 * c2 * coriolis - g * s12,  //
        0.0, 0.0, 0.0, 0.0, a(0) + a(1), 0.0, l1 * c2 * a(0) + l1 * s2 * qd(0) * v(0) + g * c12,
        -l1 * s2 * a(0) + l1 * c2 * qd(0) * v(0) - g * s12;
    return y;
  }
};

// pd_gravity -> the thesis's Chapter-6 law (its Section 6.5 setting, cold: A = 0) -> Slotine-Li in the
// middle of 1 + sin(pi t), blended over 100 steps. Checked: the largest torque step within a switch window
// [k_s, k_s + blend] is at most twice the largest step elsewhere (the laws on their own), and, stricter,
// at most twice the largest step of pd_gravity alone before the first switch (the adaptive law's own
// learning transient after its blend makes the first figure easy to meet). The unblended run below shows
// the measure can fail.
TEST(ControllerNodeDds, SwitchesAreBumplessInLockstep) {
  const std::uint32_t blend = 100;
  const RunResult r = run_with_plant(domain_for(1), "switch", switching_config(blend), 3.0);
  expect_clean_run(r, 3000);
  for (const CommandRow& c : r.commands) {
    const std::string expected = c.step < 1000 ? "pd" : c.step < 2000 ? "adaptive" : "slotine";
    ASSERT_EQ(c.controller, expected) << "step " << c.step;
    const bool blending =
        (c.step >= 1000 && c.step < 1000 + blend) || (c.step >= 2000 && c.step < 2000 + blend);
    ASSERT_EQ((c.flags & 2u) != 0, blending) << "step " << c.step;
    ASSERT_EQ(c.flags & 1u, 0u) << "step " << c.step;  // no fallback
  }
  const StepFigures f = torque_steps(r.commands, {1000, 2000}, blend);
  double pd_alone = 0.0, adaptive_alone = 0.0;
  for (std::size_t i = 1; i < r.commands.size(); ++i) {
    const double d = torque_step(r.commands[i - 1], r.commands[i]);
    if (r.commands[i].step < 1000) pd_alone = std::max(pd_alone, d);
    if (r.commands[i].step > 1000 + blend && r.commands[i].step < 2000)
      adaptive_alone = std::max(adaptive_alone, d);
  }
  std::cout << "blend " << blend << ": largest torque step at a switch " << f.at_switch << " N m; elsewhere "
            << f.elsewhere << " N m (ratio " << f.at_switch / f.elsewhere << "); pd_gravity alone "
            << pd_alone << " N m (ratio " << f.at_switch / pd_alone << "); adaptive law alone "
            << adaptive_alone << " N m\n";
  RecordProperty("torque_step_ratio", std::to_string(f.at_switch / f.elsewhere));
  RecordProperty("torque_step_ratio_to_pd", std::to_string(f.at_switch / pd_alone));
  EXPECT_LE(f.at_switch, 2.0 * f.elsewhere);
  EXPECT_LE(f.at_switch, 2.0 * pd_alone);
  // Tracking survived both switches, as Slotine-Li's Lyapunov function says it must. With K = 30, Lambda =
  // 20, Gamma = I from the end of its blend (t0 = 2.1 s), L = 1/2 s^T M s + 1/2 |p~|^2 has L' = -K |s|^2 and
  // L >= 0, so K int_t0^3 |s|^2 <= L(t0) (the dissipation, checked itself), and e' = -Lambda e + s then gives
  // |e(3)| <= |e(t0)| e^(-0.9 Lambda) + sqrt(L(t0) / (2 Lambda K)) (Cauchy-Schwarz). L(t0) from the log and
  // Appendix A: s from q and its difference quotient (Bullet's semi-implicit Euler makes it the velocity),
  // p~ the law's sum dt Y^T s over the blend (its estimate starts at the plant's parameters, p~ = 0, and its
  // first update after the seed has dt = 0).
  const double lambda = 20.0, gain = 30.0, dt = 0.001, w = std::numbers::pi;
  auto reference = [&](std::size_t k, int derivative) {
    const double t = static_cast<double>(k) * dt;
    return derivative == 0   ? 1.0 + std::sin(w * t)
           : derivative == 1 ? w * std::cos(w * t)
                             : -w * w * std::sin(w * t);
  };
  auto state = [&](std::size_t k, Eigen::Vector2d& e, Eigen::Vector2d& s, Eigen::Vector2d& q,
                   Eigen::Vector2d& qd) {
    q << r.commands[k].q[0], r.commands[k].q[1];
    qd << (r.commands[k].q[0] - r.commands[k - 1].q[0]) / dt,
        (r.commands[k].q[1] - r.commands[k - 1].q[1]) / dt;
    e = q - Eigen::Vector2d::Constant(reference(k, 0));
    s = qd - Eigen::Vector2d::Constant(reference(k, 1)) + lambda * e;
  };
  ASSERT_GT(r.commands.size(), 3000u);  // the answer to the state after the last step, at t = 3 s
  Eigen::Matrix<double, 8, 1> p_error = Eigen::Matrix<double, 8, 1>::Zero();
  Eigen::Vector2d e, s, q, qd;
  for (std::size_t k = 2001; k <= 2000 + blend; ++k) {
    state(k, e, s, q, qd);
    const Eigen::Vector2d v = Eigen::Vector2d::Constant(reference(k, 1)) - lambda * e;
    const Eigen::Vector2d a = Eigen::Vector2d::Constant(reference(k, 2)) -
                              lambda * (qd - Eigen::Vector2d::Constant(reference(k, 1)));
    p_error -= dt * AppendixA::regressor(q, qd, v, a).transpose() * s;
  }
  const double lyapunov = 0.5 * s.dot(AppendixA::inertia(q(1)) * s) + 0.5 * p_error.squaredNorm();
  const double error_bound = e.norm() * std::exp(-0.9 * lambda) + std::sqrt(lyapunov / (2.0 * lambda * gain));
  double dissipated = 0.0;
  for (std::size_t k = 2001 + blend; k <= 3000; ++k) {
    state(k, e, s, q, qd);
    dissipated += gain * s.squaredNorm() * dt;
  }
  std::cout << "Slotine-Li from t0 = 2.1 s: L(t0) = " << lyapunov << " (|p~| " << p_error.norm()
            << "), K int |s|^2 = " << dissipated << "; |e(3)| = " << e.norm() << " rad, bound " << error_bound
            << " rad\n";
  // The commands are the laws they are named after, recomputed here from the logged states (the thesis's
  // equations, not the project's code): (6.11)-(6.13) from its seed at step 1000 (A = 0, alpha's clock
  // starting there, sigma = |q'|, the law stepped with the previous sample's s, zeta, sigma, alpha), and
  // Slotine-Li (4.16)-(4.17) with Appendix A's parameters and regressor from step 2000.
  double adaptive_gap = 0.0, slotine_gap = 0.0;
  {
    Eigen::Matrix<double, 2, 7> a_matrix = Eigen::Matrix<double, 2, 7>::Zero();
    Eigen::Matrix<double, 8, 1> p_hat;  // the plant's: [m l^2, m, m l, 0] per link (point masses)
    p_hat << 10.0 * 0.49, 10.0, 10.0 * 0.7, 0.0, 5.0 * 0.25, 5.0, 5.0 * 0.5, 0.0;
    Eigen::Matrix<double, 7, 1> zeta_prev = Eigen::Matrix<double, 7, 1>::Zero();
    Eigen::Vector2d s_prev = Eigen::Vector2d::Zero();
    double sigma_prev = 0.0, elapsed_prev = 0.0;
    for (std::size_t k = 1000; k <= 3000; ++k) {
      state(k, e, s, q, qd);
      const Eigen::Vector2d ed = qd - Eigen::Vector2d::Constant(reference(k, 1));
      const Eigen::Vector2d v = Eigen::Vector2d::Constant(reference(k, 1)) - lambda * e;
      const Eigen::Vector2d a = Eigen::Vector2d::Constant(reference(k, 2)) - lambda * ed;
      const Eigen::Vector2d tau(r.commands[k].tau[0], r.commands[k].tau[1]);
      if (k < 2000) {
        const double elapsed = static_cast<double>(k) * dt - 1.0;
        if (k > 1000) {
          Eigen::Matrix<double, 7, 1> inverse_alpha;
          const double alpha_mv = 0.1 + 100.0 * std::exp(-elapsed_prev / 0.1);
          inverse_alpha << 1.0 / alpha_mv, 1.0 / alpha_mv, Eigen::Vector4d::Constant(1.0 / alpha_mv),
              1.0 / 0.0025;
          a_matrix +=
              dt * (-s_prev * zeta_prev.cwiseProduct(inverse_alpha).transpose() - sigma_prev * a_matrix);
        }
        Eigen::Matrix<double, 7, 1> zeta;
        zeta << a, qd(0) * v, qd(1) * v, 1.0;
        if (k >= 1000 + blend)
          adaptive_gap = std::max(adaptive_gap, (tau - (-gain * s + a_matrix * zeta)).cwiseAbs().maxCoeff());
        zeta_prev = zeta;
        s_prev = s;
        sigma_prev = qd.norm();
        elapsed_prev = elapsed;
      } else {
        const Eigen::Matrix<double, 2, 8> y = AppendixA::regressor(q, qd, v, a);
        if (k > 2000) p_hat -= dt * y.transpose() * s;
        if (k >= 2000 + blend)
          slotine_gap = std::max(slotine_gap, (tau - (-gain * s + y * p_hat)).cwiseAbs().maxCoeff());
      }
    }
  }
  std::cout << "largest difference from the recomputed laws: adaptive " << adaptive_gap << " N m, Slotine-Li "
            << slotine_gap << " N m\n";
  // Round-off only: the 17-digit logged q give q' to about |q| eps / dt = 1e-12 rad/s; through K, Lambda and
  // the law's gains (1/alpha up to 400) summed over 1000 steps that stays below 1e-8 N m.
  EXPECT_LT(adaptive_gap, 1e-8);
  EXPECT_LT(slotine_gap, 1e-8);
  RecordProperty("final_error", std::to_string(e.norm()));
  EXPECT_LE(dissipated, lyapunov);   // L' = -K |s|^2 and L >= 0
  EXPECT_LT(e.norm(), error_bound);  // e' = -Lambda e + s with int |s|^2 <= L(t0) / K
}

TEST(ControllerNodeDds, UnblendedSwitchJumps) {
  const RunResult r = run_with_plant(domain_for(2), "jump", switching_config(0), 1.2);
  expect_clean_run(r, 1200);
  double pd_alone = 0.0;
  for (std::size_t i = 1; i < 1000; ++i)
    pd_alone = std::max(pd_alone, torque_step(r.commands[i - 1], r.commands[i]));
  const double jump = torque_step(r.commands[999], r.commands[1000]);
  std::cout << "blend 0: torque step at the switch " << jump << " N m, pd_gravity alone " << pd_alone
            << " N m\n";
  EXPECT_GT(jump, 2.0 * pd_alone);
}

// A law (PD + gravity) that returns NaN from its 1001st update on: the node switches to hold at step 1000,
// no NaN reaches the plant and the arm stays where it was caught. At t = 1 s the arm moves at about
// -pi rad/s; the hold law (PD 400/40 + gravity; shoulder inertia ~12 kg m^2, omega_n = 5.8 rad/s, damping
// 0.29) lets it swing about v/omega_n = 0.55 rad, decaying as exp(-1.7 t): 1.5 s later the swing is below
// 0.55 exp(-2.5) = 0.05 rad and the speed below pi exp(-2.5) = 0.26 rad/s (bounds 0.1 rad, 0.5 rad/s).
TEST(ControllerNodeDds, NanControllerIsReplacedByHold) {
  const std::string config =
      "controllers:\n"
      "  - {name: bad, type: nan_after, params: {after: 1000, damp_velocity_error: 1}}\n"
      "trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n";
  const RunResult r = run_with_plant(domain_for(3), "nan", config, 2.5, {"--enable-test-controllers"});
  expect_clean_run(r, 2500);
  for (const CommandRow& c : r.commands) {
    ASSERT_EQ(c.controller, c.step < 1000 ? "bad" : "hold") << "step " << c.step;
    ASSERT_EQ((c.flags & 1u) != 0, c.step >= 1000) << "step " << c.step;
    for (double t : c.tau) ASSERT_TRUE(std::isfinite(t)) << "step " << c.step;
  }
  EXPECT_EQ(json_number(r.plant_summary, "not_finite"), 0.0);
  const std::vector<double> q = json_array(r.plant_summary, "final_q"),
                            qd = json_array(r.plant_summary, "final_qd");
  ASSERT_EQ(q.size(), 2u) << r.plant_summary;
  ASSERT_EQ(qd.size(), 2u) << r.plant_summary;
  const std::vector<double>& caught = r.commands[1000].q;
  ASSERT_EQ(caught.size(), 2u);
  const Model model = load_robot("thesis2link");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GE(q[i], model.links[i].limits.lower);
    EXPECT_LE(q[i], model.links[i].limits.upper);
    EXPECT_NEAR(q[i], caught[i], 0.1) << "joint " << i;
    EXPECT_LT(std::abs(qd[i]), 0.5) << "joint " << i;
  }
  EXPECT_TRUE(std::regex_search(r.node_stdout, std::regex("\"fallback_active\":\\s*true"))) << r.node_stdout;
  EXPECT_NE(r.node_stdout.find("non-finite"), std::string::npos) << r.node_stdout;
}

// The test plays a lockstep plant: bad states are answered with the hold torque, a stray writer is
// ignored, `ntv switch` switches at the next step and reports it, an unknown name is refused.
class FakePlant {
 public:
  explicit FakePlant(int domain)
      : participant_(static_cast<std::uint32_t>(domain), tp::loopback_config()),
        state_topic_(participant_),
        command_topic_(participant_),
        node_topic_(participant_),
        state_writer_(participant_, state_topic_, tp::QosProfile::keep_all()),
        stray_writer_(participant_, state_topic_, tp::QosProfile::keep_all()),
        command_reader_(participant_, command_topic_, tp::QosProfile::keep_all()),
        node_writer_(participant_, node_topic_, tp::QosProfile::latched()),
        estimate_topic_(participant_),
        estimate_writer_(participant_, estimate_topic_, tp::QosProfile::keep_all()),
        waitset_(participant_) {
    waitset_.attach(command_reader_, 1);
  }

  bool wait_for_node() {
    return ntvarm::testing::wait_for_matched_writers(command_reader_, 1, seconds(30)) &&
           ntvarm::testing::wait_for_matched_readers(state_writer_, 1, seconds(30));
  }

  void publish_state(const tp::Writer<msg::JointState>& w, std::uint64_t k, Eigen::VectorXd q,
                     Eigen::VectorXd qd) {
    tp::Sample<msg::JointState> s;
    s->step = k;
    s->sim_time = static_cast<double>(k) * 1e-3;
    // assign_joints refuses NaN, so NaN goes in through the raw buffer.
    const bool has_nan = !q.allFinite();
    Eigen::VectorXd finite_q = q.unaryExpr([](double x) { return std::isfinite(x) ? x : 0.0; });
    tp::assign_joints(s->q, finite_q, "q");
    if (has_nan) {
      for (Eigen::Index i = 0; i < q.size(); ++i) s->q._buffer[i] = q(i);
    }
    tp::assign_joints(s->qd, qd, "qd");
    tp::assign_joints(s->q_true, finite_q, "q_true");
    tp::assign_joints(s->qd_true, qd, "qd_true");
    w.write(s);
  }

  // Publishes the state of step k and returns the command answering it (nothing after 10 s). The first
  // state is sent again every 0.5 s until answered: a sample written while the node's reader has not yet
  // discovered this writer (discovery is not symmetric) is lost; the node ignores the repeats.
  std::optional<CommandRow> exchange(std::uint64_t k, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    publish_state(state_writer_, k, q, qd);
    const auto deadline = std::chrono::steady_clock::now() + seconds(10);
    auto resend = std::chrono::steady_clock::now() + milliseconds(500);
    while (std::chrono::steady_clock::now() < deadline) {
      if (first_ && std::chrono::steady_clock::now() > resend) {
        publish_state(state_writer_, k, q, qd);
        resend += milliseconds(500);
      }
      std::optional<CommandRow> got;
      command_reader_.take_each([&](const msg::JointCommand& c, const tp::SampleInfo&) {
        if (c.step != k) return;
        CommandRow r;
        r.step = c.step;
        r.controller = std::string(tp::to_string_view(c.controller));
        r.flags = c.flags;
        for (double t : tp::view(c.tau)) r.tau.push_back(t);
        got = r;
      });
      if (got) {
        first_ = false;
        return got;
      }
      waitset_.wait(milliseconds(100));
    }
    return std::nullopt;
  }

  void finish() {
    tp::Sample<msg::NodeStatus> s;
    tp::assign_string(s->node, "plant", "node");
    tp::assign_string(s->role, "plant", "role");
    s->state = ntvarm_msg_NODE_FINISHED;
    node_writer_.write(s);
  }

  const tp::Writer<msg::JointState>& stray() const { return stray_writer_; }

  void publish_estimate(std::uint64_t stamp, const Eigen::VectorXd& parameters) {
    tp::Sample<msg::ParameterEstimate> e;
    e->step = stamp;
    tp::assign_string(e->estimator, "test", "estimator");
    tp::assign_parameters(e->parameters, parameters, "parameters");
    e->valid = true;
    estimate_writer_.write(e);
  }

  // Publishes the state of step k and waits up to `wait` for its command.
  std::optional<CommandRow> exchange_within(std::uint64_t k, const Eigen::VectorXd& q,
                                            std::chrono::milliseconds wait) {
    publish_state(state_writer_, k, q, Eigen::VectorXd::Zero(q.size()));
    return receive(k, wait);
  }

  std::optional<CommandRow> receive(std::uint64_t k, std::chrono::milliseconds wait) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    do {
      std::optional<CommandRow> got;
      command_reader_.take_each([&](const msg::JointCommand& c, const tp::SampleInfo&) {
        if (c.step != k) return;
        CommandRow r;
        r.step = c.step;
        r.controller = std::string(tp::to_string_view(c.controller));
        r.flags = c.flags;
        got = r;
      });
      if (got) return got;
      waitset_.wait(milliseconds(20));
    } while (std::chrono::steady_clock::now() < deadline);
    return std::nullopt;
  }

 private:
  tp::Participant participant_;
  tp::Topic<msg::JointState> state_topic_;
  tp::Topic<msg::JointCommand> command_topic_;
  tp::Topic<msg::NodeStatus> node_topic_;
  tp::Writer<msg::JointState> state_writer_, stray_writer_;
  tp::Reader<msg::JointCommand> command_reader_;
  tp::Writer<msg::NodeStatus> node_writer_;
  tp::Topic<msg::ParameterEstimate> estimate_topic_;
  tp::Writer<msg::ParameterEstimate> estimate_writer_;
  tp::WaitSet waitset_;
  bool first_ = true;
};

TEST(ControllerNodeDds, SurvivesBadInputAndSwitchesOnRequest) {
  const int domain = domain_for(4);
  ChildProcess node(
      {NTVARM_CONTROLLER_NODE_BIN, "--name", "ctrl", "--controller", "pd=pd_gravity", "--controller",
       "ct=computed_torque", "--active", "pd", "--trajectory", "hold", "--log-level", "warn"},
      domain, temp_path("fake.node"));
  FakePlant plant(domain);
  ASSERT_TRUE(plant.wait_for_node()) << node.err();
  const Eigen::Vector2d q(0.3, 0.2), qd = Eigen::Vector2d::Zero();
  std::uint64_t k = 0;
  for (; k < 100; ++k) {
    if (k == 10) plant.publish_state(plant.stray(), 1000000, q, qd);  // must not derail the step sequence
    Eigen::VectorXd qk = q;
    if (k == 50) qk = Eigen::VectorXd::Constant(1, 0.3);  // wrong size
    if (k == 60) qk(1) = std::nan("");
    auto c = plant.exchange(k, qk, qd);
    ASSERT_TRUE(c) << "no command for step " << k << "\n" << node.err();
    ASSERT_EQ(c->tau.size(), 2u);
    for (double t : c->tau) ASSERT_TRUE(std::isfinite(t));
    if (k == 50 || k == 60) {
      EXPECT_EQ(c->controller, "hold");
      EXPECT_EQ(c->flags, 1u | 4u);  // COMMAND_FALLBACK | COMMAND_STALE
    } else {
      EXPECT_EQ(c->controller, "pd") << "step " << k;
      EXPECT_EQ(c->flags, 0u) << "step " << k;
    }
  }
  // ntv switch: the node answers once the switch took effect at the next step, so keep stepping.
  ChildProcess sw({NTVARM_NTV_BIN, "switch", "ct", "--timeout", "20"}, domain, temp_path("fake.switch"));
  std::uint64_t first_ct = 0;
  for (; sw.running() && k < 30000; ++k) {
    const auto c = plant.exchange(k, q, qd);
    ASSERT_TRUE(c) << "no command for step " << k << "\n" << node.err();
    if (c->controller == "ct" && first_ct == 0) first_ct = k;
    if (first_ct) {
      EXPECT_EQ(c->controller, "ct") << "step " << k;
    }
    std::this_thread::sleep_for(milliseconds(2));
  }
  EXPECT_EQ(sw.wait_for(seconds(1)), 0) << sw.out() << sw.err();
  EXPECT_GT(first_ct, 0u);
  EXPECT_NE(sw.out().find("accepted"), std::string::npos) << sw.out();
  ChildProcess refused({NTVARM_NTV_BIN, "switch", "nope", "--timeout", "20"}, domain,
                       temp_path("fake.refused"));
  EXPECT_EQ(refused.wait_for(seconds(25)), 1) << refused.out() << refused.err();
  EXPECT_NE(refused.out().find("unknown controller 'nope'"), std::string::npos) << refused.out();
  plant.finish();
  EXPECT_EQ(node.wait_for(seconds(10)), 0) << node.err();
  const std::string summary = node.out();
  EXPECT_EQ(json_number(summary, "bad_states"), 2.0) << summary;
  EXPECT_EQ(json_number(summary, "foreign_states"), 1.0) << summary;
  EXPECT_EQ(json_number(summary, "switch_count"), 1.0) << summary;
}

// Lockstep with an estimator every 10 steps and L = 1: the command of step 11 waits for the estimate
// stamped 10. One that does not come is waited for, with a progress message every estimate timeout, and
// after the wait limit the run fails: it never goes on with a result that depends on the timing.
TEST(ControllerNodeDds, LockstepWaitsForTheEstimate) {
  const int domain = domain_for(5);
  ChildProcess node(
      {NTVARM_CONTROLLER_NODE_BIN, "--name", "ctrl", "--controller", "stc=self_tuning_computed_torque",
       "--trajectory", "hold", "--estimate-every", "10", "--estimate-latency-steps", "1",
       "--estimate-timeout", "0.5", "--estimate-wait-limit", "3", "--log-level", "warn"},
      domain, temp_path("estimate.node"));
  FakePlant plant(domain);
  ASSERT_TRUE(plant.wait_for_node()) << node.err();
  const Eigen::Vector2d q(0.3, 0.2);
  for (std::uint64_t k = 0; k <= 10; ++k) {
    const auto c = plant.exchange_within(k, q, seconds(10));
    ASSERT_TRUE(c) << "step " << k << "\n" << node.err();
    EXPECT_EQ(c->flags, 0u);
  }
  // Step 11 needs the estimate of step 10: no command while it is missing (longer than the timeout).
  EXPECT_FALSE(plant.exchange_within(11, q, milliseconds(1000)));
  plant.publish_estimate(10, inertial_parameters(load_robot("thesis2link")));
  const auto c11 = plant.receive(11, seconds(10));
  ASSERT_TRUE(c11) << node.err();
  EXPECT_EQ(c11->flags, 0u);
  for (std::uint64_t k = 12; k <= 20; ++k)
    ASSERT_TRUE(plant.exchange_within(k, q, seconds(10))) << "step " << k;
  // The estimate of step 20 never comes: no command for step 21, and after the 3 s limit the node fails.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(plant.exchange_within(21, q, seconds(2)));
  const std::optional<int> rc = node.wait_for(seconds(10));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(rc, std::optional<int>(2)) << node.err();
  EXPECT_GE(waited, 3.0);
  EXPECT_NE(node.err().find("still waiting for the estimate stamped 20"), std::string::npos) << node.err();
  EXPECT_NE(node.err().find("no estimate stamped 20 for step 21"), std::string::npos) << node.err();
}

// A lockstep run that fails by the estimate wait limit while the plant goes on sending states: the node ends
// with its failure exit code, not a signal. The states keep arriving while the node is torn down, and each
// one makes DDS's receive thread call the state listener; the jumps are dropped and counted, which touches
// the node's members. A listener left installed past the members it uses reads and writes freed memory,
// which rarely crashes by itself: under valgrind (when installed) any such access makes the exit code 99.
TEST(ControllerNodeDds, FailedLockstepRunEndsCleanlyWhileStatesKeepComing) {
  const bool memcheck = std::filesystem::exists("/usr/bin/valgrind");
  for (int run = 0; run < (memcheck ? 1 : 3); ++run) {
    const int domain = domain_for(7);
    std::vector<std::string> args = {NTVARM_CONTROLLER_NODE_BIN,
                                     "--name",
                                     "ctrl",
                                     "--controller",
                                     "stc=self_tuning_computed_torque",
                                     "--trajectory",
                                     "hold",
                                     "--estimate-every",
                                     "10",
                                     "--estimate-latency-steps",
                                     "1",
                                     "--estimate-timeout",
                                     "0.2",
                                     "--estimate-wait-limit",
                                     "1",
                                     "--log-level",
                                     "warn"};
    if (memcheck)
      args.insert(args.begin(),
                  {"/usr/bin/valgrind", "-q", "--error-exitcode=99", "--undef-value-errors=no"});
    ChildProcess node(args, domain, temp_path("failing.node"));
    FakePlant plant(domain);
    ASSERT_TRUE(plant.wait_for_node()) << node.err();
    const Eigen::Vector2d q(0.3, 0.2);
    for (std::uint64_t k = 0; k <= 10; ++k)
      ASSERT_TRUE(plant.exchange_within(k, q, seconds(20))) << k << "\n" << node.err();
    // Step 11 waits for the estimate of step 10, which never comes. Meanwhile and after, states far beyond
    // the step gap (dropped as jumps) arrive every 0.2 ms until the node has exited.
    plant.exchange_within(11, q, milliseconds(0));
    std::optional<int> rc;
    const auto until = std::chrono::steady_clock::now() + seconds(60);
    for (std::uint64_t k = 1u << 30; !rc && std::chrono::steady_clock::now() < until; ++k) {
      plant.exchange_within(k, q, milliseconds(0));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      rc = node.wait_for(milliseconds(0));
    }
    ASSERT_EQ(rc, std::optional<int>(2)) << "run " << run << "\n" << node.err();
    EXPECT_NE(node.err().find("no estimate stamped 10 for step 11"), std::string::npos) << node.err();
  }
}

// The request verbs take --run-id through the nodes' own check (node::check_run_id): a run id no node can
// have (a DDS partition wildcard) is refused on the command line, before any search for the node.
TEST(NtvRequestVerbs, RefuseARunIdNoNodeCanHave) {
  const int domain = domain_for(8);
  const std::vector<std::vector<std::string>> verbs = {
      {"sim", "pause"}, {"switch", "pd"}, {"wire", "set", "state", "delay=1ms"}, {"wire", "show"}};
  for (const auto& verb : verbs) {
    std::vector<std::string> args = {NTVARM_NTV_BIN};
    args.insert(args.end(), verb.begin(), verb.end());
    args.insert(args.end(), {"--run-id", "run*", "--domain", std::to_string(domain)});
    args.insert(args.end(), {"--timeout", "20"});
    ChildProcess ntv(args, domain, temp_path("runid"));
    const std::optional<int> rc = ntv.wait_for(seconds(10));  // refused at once, not after the search
    ASSERT_TRUE(rc) << verb[0];
    EXPECT_NE(*rc, 0) << verb[0];
    EXPECT_NE(ntv.err().find("DDS partition wildcards"), std::string::npos) << verb[0] << ": " << ntv.err();
  }
}

}  // namespace
}  // namespace ntvarm::test
