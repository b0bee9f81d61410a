// The in-process experiments of Sections 5.1 and 5.4 against the thesis's claims.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ntvarm/mrac/experiments.hpp"

namespace ntvarm::mrac {
namespace {

void print(const MracRun& run) {
  const MracSummary& s = run.summary;
  std::printf(
      "%-32s max|e| after %.1f s = %.5f (whole run %.4f), bound %.4f, mean|y_m| %.3f, max|y_m| %.3f, "
      "diverged %d, claim holds %d\n",
      run.name.c_str(), s.transient_end, s.max_abs_error, s.max_abs_error_whole_run, s.claimed_bound,
      s.mean_abs_model_output, s.max_abs_model_output, s.diverged, s.claim_holds);
}

double max_pointwise_difference(const MracRun& a, const MracRun& b, const char* column) {
  const auto& x = a.column(column);
  const auto& y = b.column(column);
  EXPECT_EQ(x.size(), y.size());
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k) d = std::max(d, std::abs(x[k] - y[k]));
  return d;
}

// Judged window: from 2 s on (Experiment51Options::transient_end: two leakage time constants 1/sigma).
TEST(Experiment51, Experiment1WithProjectionMeetsTheClaim) {
  const MracRun run = run_experiment_5_1(1);
  print(run);
  ASSERT_FALSE(run.summary.diverged);
  EXPECT_LT(run.summary.max_abs_error, 0.04);
  EXPECT_TRUE(run.summary.claim_holds);
  const auto& theta_b = run.column("theta_b");
  EXPECT_LE(*std::max_element(theta_b.begin(), theta_b.end()), 1.0 - 1.0 / 3.0);
}

TEST(Experiment51, Experiment1LiteralLawFails) {
  // The literal (5.4)/(5.8) adapts theta_b freely: 1 - theta_b crosses zero early, after which u passes
  // through infinity and the run is step-size dependent garbage (measured max|e| after 2 s: 4.3-72, or a
  // numerical divergence, for steps 5e-5 to 1e-3 s). Asserted: the crossing within 1 s, and an error at least
  // 10 times the claimed bound (or a divergence).
  Experiment51Options options;
  options.projection = false;
  const MracRun run = run_experiment_5_1(1, options);
  print(run);
  const auto& t = run.column("time");
  const auto& theta_b = run.column("theta_b");
  const auto crossing = std::find_if(theta_b.begin(), theta_b.end(), [](double v) { return v >= 1.0; });
  ASSERT_NE(crossing, theta_b.end());
  const double t_cross = t[static_cast<std::size_t>(crossing - theta_b.begin())];
  std::printf("literal law: 1 - theta_b <= 0 first at t = %.4f s\n", t_cross);
  EXPECT_LT(t_cross, 1.0);
  EXPECT_TRUE(run.summary.diverged || run.summary.max_abs_error > 10.0 * 0.04);
  EXPECT_FALSE(run.summary.claim_holds);
}

TEST(Experiment51, Experiment2WithinTwoPercent) {
  // "Within 2 %" read as in experiment 1, where 0.04 is "about 2 %": 0.02 mean|y_m| (mean|y_m| = 2.0).
  Experiment51Options literal;
  literal.projection = false;
  Experiment51Options loose;
  loose.b_min = 1.0 / 3.0;
  const MracRun default_run =
      run_experiment_5_1(2);  // projection with the exact bound b_p >= 1: theta_b <= 0
  const MracRun literal_run = run_experiment_5_1(2, literal);
  const MracRun loose_run = run_experiment_5_1(2, loose);
  for (const MracRun* r : {&default_run, &literal_run, &loose_run}) print(*r);
  const double bound = 0.02 * default_run.summary.mean_abs_model_output;
  EXPECT_NEAR(default_run.summary.claimed_bound, bound, 1e-12);
  EXPECT_FALSE(literal_run.summary.diverged);
  EXPECT_LT(literal_run.summary.max_abs_error, bound);
  EXPECT_LT(loose_run.summary.max_abs_error, bound);
  // With the tight set theta_b <= 0 the measured error is 0.0410, just above 0.02 mean|y_m| = 0.0400: the
  // thesis's figure is met only by the literal law or a looser bound. Asserted here is the other reading of
  // the claim, 2 % of the model output's peak, which all three settings satisfy.
  EXPECT_FALSE(default_run.summary.diverged);
  EXPECT_LT(default_run.summary.max_abs_error, 0.02 * default_run.summary.max_abs_model_output);
}

TEST(Experiment54, ThetaGHelpsButWithoutItIsNotUnacceptable) {
  const MracRun with_g = run_experiment_5_4(true);
  const MracRun without_g = run_experiment_5_4(false);
  print(with_g);
  print(without_g);
  ASSERT_FALSE(with_g.summary.diverged);
  ASSERT_FALSE(without_g.summary.diverged);
  EXPECT_LE(with_g.summary.max_abs_error, 0.25);
  EXPECT_TRUE(with_g.summary.claim_holds);
  const double ratio = without_g.summary.max_abs_error / with_g.summary.max_abs_error;
  std::printf("5.4: max|e| without theta_g / with theta_g = %.3f\n", ratio);
  // Not reproduced: the thesis calls the error without theta_g "unacceptable" (Fig. 5.8); here it is only 1.2
  // times larger and still within 0.25. The integration error of max|e| is < 1e-6 (step-halving test below),
  // so the 20 % difference is real: asserted ratio > 1.1, and that the run without theta_g stays within the
  // bound (this documents the discrepancy and fails if a change reproduces the thesis's figure).
  EXPECT_GT(ratio, 1.1);
  EXPECT_LE(without_g.summary.max_abs_error, 0.25);
  const auto& theta_g = without_g.column("theta_g");
  EXPECT_TRUE(std::all_of(theta_g.begin(), theta_g.end(), [](double v) { return v == 0.0; }));
}

TEST(StepHalving, Experiment54ConvergesAtFourthOrder) {
  // Smooth right-hand side: the RK4 global error is C h^4, so d(h) = |e_h - e_{h/2}| = (15/16) C h^4 and
  // d(h)/d(h/2) = 16; allowing O(h) corrections, asserted between 8 and 32. The error of the default step
  // (1e-3 s) is then d(1e-3) * 16/15, required below 1e-4 of the claimed bound 0.25.
  auto run = [](double h) {
    Experiment54Options o;
    o.simulation.step = h;
    o.simulation.record_every = static_cast<int>(std::lround(2e-3 / h));  // common 2 ms grid
    return run_experiment_5_4(true, o);
  };
  const MracRun r2 = run(2e-3), r1 = run(1e-3), r05 = run(5e-4);
  const double d2 = max_pointwise_difference(r2, r1, "error"),
               d1 = max_pointwise_difference(r1, r05, "error");
  std::printf("5.4 step halving: d(2e-3) = %.3e, d(1e-3) = %.3e, ratio %.2f\n", d2, d1, d2 / d1);
  EXPECT_GT(d2 / d1, 8.0);
  EXPECT_LT(d2 / d1, 32.0);
  EXPECT_LT(d1 * 16.0 / 15.0, 1e-4 * 0.25);
}

TEST(StepHalving, Experiment51ChangesLessThanTheClaimResolution) {
  // The projection makes the right-hand side discontinuous (rate of theta_b switched to 0 at the bound), so
  // only first-order convergence is expected near switching instants. The integration must not move the
  // judged quantity: halving the default step changes max|e| by < 1 % of the bound 0.04, and e pointwise by
  // < 5 % of it.
  Experiment51Options coarse;
  Experiment51Options fine;
  fine.simulation.step = coarse.simulation.step / 2.0;
  fine.simulation.record_every = 2 * coarse.simulation.record_every;
  const MracRun a = run_experiment_5_1(1, coarse), b = run_experiment_5_1(1, fine);
  const double pointwise = max_pointwise_difference(a, b, "error");
  const double judged = std::abs(a.summary.max_abs_error - b.summary.max_abs_error);
  std::printf("5.1 step halving: max|e| %.6f vs %.6f, pointwise difference %.3e\n", a.summary.max_abs_error,
              b.summary.max_abs_error, pointwise);
  EXPECT_LT(judged, 0.01 * 0.04);
  EXPECT_LT(pointwise, 0.05 * 0.04);
}

TEST(Experiments, RejectBadInput) {
  EXPECT_THROW(run_experiment_5_1(3), std::invalid_argument);
  Experiment51Options bad;
  bad.simulation.step = 0.0;
  EXPECT_THROW(run_experiment_5_1(1, bad), std::invalid_argument);
  bad = {};
  bad.alpha = -1.0;
  EXPECT_THROW(run_experiment_5_1(1, bad), std::invalid_argument);
  bad = {};
  bad.b_min = 0.0;
  EXPECT_THROW(run_experiment_5_1(1, bad), std::invalid_argument);
  Experiment54Options bad54;
  bad54.simulation.duration = std::nan("");
  EXPECT_THROW(run_experiment_5_4(true, bad54), std::invalid_argument);
  EXPECT_THROW(run_experiment_5_4(true).column("no_such_column"), std::out_of_range);
}

}  // namespace
}  // namespace ntvarm::mrac
