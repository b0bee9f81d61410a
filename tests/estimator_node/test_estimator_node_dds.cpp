// estimator_node over DDS with plant_node and controller_node in lockstep on thesis2link (child processes,
// each test on its own domain): the thesis's Section 7.5 experiment, a run without persistent excitation
// with measurement noise, and the estimator killed mid-run.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/child_process.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace ntvarm::test {
namespace {

using ntvarm::testing::ChildProcess;
using std::chrono::seconds;

int domain_for(int offset) { return transport::test_domain_id(offset); }

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ntvarm_estnode_" + std::to_string(getpid()) + "_" + name))
      .string();
}

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\":\\s*([-0-9.eE+]+)");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::stod(m[1].str()) : std::nan("");
}

// Rows of a CSV with a header, as numbers.
std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string field;
    std::vector<double> row;
    while (std::getline(s, field, ',')) row.push_back(std::stod(field));
    rows.push_back(std::move(row));
  }
  return rows;
}

struct Scenario {
  std::string name;
  double duration = 6.0;
  bool estimator = true;
  std::vector<std::string> trajectory = {"--trajectory", "cosine", "--frequency", "0.5", "--amplitude", "1"};
  std::vector<std::string> plant_extra, estimator_extra;
  double kill_estimator_at = 0.0;  // s of simulated time (0: never)
  double estimate_timeout = 0.1;   // the controller's wait for one estimate [s of wall time]
};

struct Result {
  std::string plant_summary, controller_summary, estimator_summary;
  std::vector<std::vector<double>> plant_log, estimates;  // plant: step,t,q1,q2,qd1,qd2,q_true1,q_true2,...
  int plant_exit = -1, controller_exit = -1, estimator_exit = -1;
  double wall_s = 0.0;
};

// The self-tuning computed-torque controller (7.2) of the thesis's Section 7.5: K_v = 40, K_p = 400, link 2
// unknown with all its parameters starting at 0; an estimate every 10 steps, applied one step later.
Result run(const Scenario& sc, int domain) {
  const std::string est_log = temp_path(sc.name + ".est.csv"), plant_log = temp_path(sc.name + ".plant.csv"),
                    summary = temp_path(sc.name + ".summary.json"), est_out = temp_path(sc.name + ".est.out"),
                    ctrl_out = temp_path(sc.name + ".ctrl.out"),
                    plant_out = temp_path(sc.name + ".plant.out");
  const std::string d = std::to_string(domain);
  const auto started = std::chrono::steady_clock::now();
  std::unique_ptr<ChildProcess> estimator;
  if (sc.estimator) {
    std::vector<std::string> args = {"--domain", d,    "--name", "est",   "--source",    "ctrl",
                                     "--every",  "10", "--log",  est_log, "--log-level", "warn"};
    args.insert(args.end(), sc.estimator_extra.begin(), sc.estimator_extra.end());
    estimator = std::make_unique<ChildProcess>(NTVARM_ESTIMATOR_NODE_BIN, args, est_out);
  }
  std::vector<std::string> ctrl_args = {"--domain",
                                        d,
                                        "--name",
                                        "ctrl",
                                        "--controller",
                                        "stct=self_tuning_computed_torque",
                                        "--param",
                                        "stct.kv=40",
                                        "--param",
                                        "stct.kp=400",
                                        "--param",
                                        "stct.unknown_links=1",
                                        "--param",
                                        "stct.initial_unknown_parameters=0,0,0,0,0,0,0,0,0,0",
                                        "--estimate-every",
                                        sc.estimator ? "10" : "0",
                                        "--estimate-latency-steps",
                                        "1",
                                        "--estimate-timeout",
                                        std::to_string(sc.estimate_timeout),
                                        "--estimate-give-up-after",
                                        sc.kill_estimator_at > 0.0 ? "3" : "0",
                                        "--log-level",
                                        "warn"};
  ctrl_args.insert(ctrl_args.end(), sc.trajectory.begin(), sc.trajectory.end());
  // The loop's peers by name, as the launcher names them: step 0 waits until the plant's state writer and
  // the controller's command writer have matched every reader that must see the run from its first sample
  // (an estimator that missed the first states would estimate from other data: a run that depends on timing).
  const std::string loop_peers = sc.estimator ? "ctrl,est" : "ctrl";
  ctrl_args.insert(ctrl_args.end(),
                   {"--state-writers", "plant", "--command-readers", sc.estimator ? "plant,est" : "plant"});
  ChildProcess controller(NTVARM_CONTROLLER_NODE_BIN, ctrl_args, ctrl_out);
  std::vector<std::string> plant_args = {"--domain",
                                         d,
                                         "--robot",
                                         "thesis2link",
                                         "--mode",
                                         "lockstep",
                                         "--dt",
                                         "0.001",
                                         "--duration",
                                         std::to_string(sc.duration),
                                         "--source",
                                         "ctrl",
                                         "--summary",
                                         summary,
                                         "--log",
                                         plant_log,
                                         "--log-level",
                                         "warn",
                                         "--peers",
                                         loop_peers,
                                         "--state-readers",
                                         loop_peers,
                                         "--command-writers",
                                         "ctrl"};
  plant_args.insert(plant_args.end(), sc.plant_extra.begin(), sc.plant_extra.end());
  ChildProcess plant(NTVARM_PLANT_NODE_BIN, plant_args, plant_out);
  Result r;
  if (estimator && sc.kill_estimator_at > 0.0) {
    // Kill once the estimator has published past the given time (its log is written per estimate).
    const auto give_up = std::chrono::steady_clock::now() + seconds(120);
    while (std::chrono::steady_clock::now() < give_up && estimator->running()) {
      const auto rows = read_csv(est_log);
      if (!rows.empty() && rows.back().size() > 1 && rows.back()[1] >= sc.kill_estimator_at) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    estimator->kill(SIGKILL);
  }
  r.plant_exit = plant.wait_for(seconds(240));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  r.controller_exit = controller.wait_for(seconds(10));
  if (estimator) r.estimator_exit = estimator->wait_for(seconds(10));
  r.plant_summary = ntvarm::testing::read_file(summary);
  r.controller_summary = ntvarm::testing::read_file(ctrl_out);
  if (estimator) r.estimator_summary = ntvarm::testing::read_file(est_out);
  r.plant_log = read_csv(plant_log);
  if (estimator) r.estimates = read_csv(est_log);
  for (const auto& p : {est_log, plant_log, summary, est_out, ctrl_out, plant_out})
    std::filesystem::remove(p);
  return r;
}

// Largest |q2_true - q2_desired| over t >= from, with q_d = 1 - cos(0.5 pi t).
double link2_error_after(const Result& r, double from) {
  double worst = 0.0;
  for (const auto& row : r.plant_log) {
    if (row.size() < 8 || row[1] < from) continue;
    worst = std::max(worst, std::abs(row[7] - (1.0 - std::cos(0.5 * std::numbers::pi * row[1]))));
  }
  return worst;
}

const std::vector<double>* estimate_at(const Result& r, double step) {
  for (const auto& row : r.estimates)
    if (row[0] == step) return &row;
  return nullptr;
}

// Estimate log columns: step, sim_time, valid, rank, residual, condition, then zeta = [Izz, m, m cx, m cy] of
// link 2 (the thesis's [T~2zz, m2, m2 c2x, m2 c2y]).
constexpr std::size_t kMass = 7, kMassCx = 8;

TEST(EstimatorNodeDds, Thesis75SelfTuningComputedTorqueLearnsLinkTwo) {
  Scenario with;
  with.name = "s75";
  with.duration = 6.0;
  const Result r = run(with, domain_for(1));
  ASSERT_EQ(r.plant_exit, 0) << r.plant_summary;
  EXPECT_EQ(json_number(r.plant_summary, "steps"), 6000.0) << r.plant_summary;
  EXPECT_EQ(json_number(r.controller_summary, "estimate_timeouts"), 0.0) << r.controller_summary;
  // Appendix A: m2 = 5 kg at the tip of l2 = 0.5 m, so m2 c2x = 2.5 kg m. The thesis: the estimate
  // converges to the true values; 1 % is the brief's bound (the prototype gave 0.5 %: the only error left
  // is the filters' discretization, O(dt) against the plant's semi-implicit Euler step).
  const auto* at5 = estimate_at(r, 5000);
  ASSERT_NE(at5, nullptr) << r.estimator_summary;
  EXPECT_EQ((*at5)[2], 1.0);  // valid
  EXPECT_NEAR((*at5)[kMass], 5.0, 0.05);
  EXPECT_NEAR((*at5)[kMassCx], 2.5, 0.025);
  const double error = link2_error_after(r, 5.0);

  Scenario without = with;
  without.name = "s75_off";
  without.estimator = false;
  const Result off = run(without, domain_for(2));
  ASSERT_EQ(off.plant_exit, 0) << off.plant_summary;
  const double error_off = link2_error_after(off, 5.0);
  std::printf(
      "7.5: m2 %.5f, m2 c2x %.5f at 5 s; link-2 error after 5 s %.3e rad (estimator off: %.3e), "
      "wall %.1f s / %.1f s\n",
      (*at5)[kMass], (*at5)[kMassCx], error, error_off, r.wall_s, off.wall_s);
  // With the estimate left at 0 the controller has no model of link 2 (M22 estimate 0) and the link falls;
  // with the estimator the error is that of computed torque with exact parameters.
  EXPECT_GT(error_off, 20.0 * error);
}

TEST(EstimatorNodeDds, StaysBoundedWithoutExcitationAndWithNoise) {
  Scenario sc;
  sc.name = "hold";
  // A 1 s minimum-jerk move to 1 rad, then held: no excitation afterwards, only measurement noise.
  sc.trajectory = {"--trajectory", "minimum_jerk"};
  sc.duration = NTVARM_HOLD_SECONDS;
  sc.plant_extra = {"--noise-type", "uniform", "--noise-q", "0.01", "--noise-qd", "0.01", "--seed", "7"};
  const Result r = run(sc, domain_for(3));
  ASSERT_EQ(r.plant_exit, 0) << r.plant_summary;
  EXPECT_EQ(json_number(r.plant_summary, "steps"), sc.duration * 1000.0) << r.plant_summary;
  ASSERT_FALSE(r.estimates.empty());
  double worst_param = 0.0;
  for (const auto& row : r.estimates)
    for (std::size_t i = 6; i < row.size(); ++i) worst_param = std::max(worst_param, std::abs(row[i]));
  const double error = [&] {
    double worst = 0.0;
    for (const auto& row : r.plant_log)
      if (row[1] >= 2.0) worst = std::max(worst, std::abs(row[7] - 1.0));
    return worst;
  }();
  const auto& last = r.estimates.back();
  std::printf(
      "hold %g s: max |zeta| %.3f, last m2 %.4f m2c2x %.4f, max link-2 error after 2 s %.3e rad, "
      "wall %.1f s\n",
      sc.duration, worst_param, last[kMass], last[kMassCx], error, r.wall_s);
  // Bounded: no parameter beyond 4x the largest true one (m2 = 5); stable: the held link stays within
  // 0.1 rad (10x the noise amplitude) of its set point.
  EXPECT_LT(worst_param, 20.0);
  EXPECT_LT(error, 0.1);
}

TEST(EstimatorNodeDds, LoopContinuesWhenTheEstimatorIsKilled) {
  Scenario sc;
  sc.name = "kill";
  sc.duration = 6.0;
  sc.kill_estimator_at = 3.0;
  sc.estimate_timeout = 0.01;  // the controller waits this long per missing estimate
  // With reliable keep-all inputs the dead estimator's readers stay matched until their lease expires and
  // the plant's state write times out about 3 s after the kill (measured; the plant then stops): see
  // NodeOptions::best_effort_inputs.
  sc.estimator_extra = {"--best-effort"};
  const Result r = run(sc, domain_for(4));
  ASSERT_EQ(r.plant_exit, 0) << r.plant_summary;
  EXPECT_EQ(json_number(r.plant_summary, "steps"), 6000.0) << r.plant_summary;
  // Not asserted: commands_applied. In 1 of 3 runs the plant missed one period (its lockstep timeout ran
  // out once around the kill: 5999 applied), which is the plant's timing, not the estimator's.
  EXPECT_EQ(r.estimator_exit, 128 + SIGKILL);
  EXPECT_GT(json_number(r.controller_summary, "estimate_timeouts"), 0.0) << r.controller_summary;
  // The estimate the controller holds was converged (3 s of the 7.5 trajectory): tracking stays as good as
  // with the estimator running (same bound as the first test's at 20x below the estimator-off error).
  const double error = link2_error_after(r, 5.0);
  std::printf("kill at 3 s: link-2 error after 5 s %.3e rad, wall %.1f s\n", error, r.wall_s);
  EXPECT_LT(error, 1e-2);
}

}  // namespace
}  // namespace ntvarm::test
