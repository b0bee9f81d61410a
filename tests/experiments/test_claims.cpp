// Judging a claim (launch/claims.hpp): the figure a band checks, the whole-run window, and the file rules
// (a documented failure must carry its band; every claim names its rate, integration and window).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "ntvarm/launch/claims.hpp"
#include "ntvarm/launch/experiment.hpp"

namespace ntvarm::launch {
namespace {

RunResult run(const std::string& label, double windowed, double whole) {
  return {label,
          "",
          {{"success", true},
           {"tracking",
            {{"max_abs_error", {windowed, 0.5 * windowed}}, {"max_abs_error_whole_run", {whole, 0.0}}}}}};
}

TEST(Claims, BandChecksTheFigureEitherWay) {
  Claim c;
  c.check = "bound";
  c.value = 0.040;
  c.expected_to_hold = false;
  c.has_band = true;
  c.band_low = 0.0402;
  c.band_high = 0.0418;
  // Fails inside its band: as documented.
  ClaimOutcome o = judge(c, {run("a", 0.0410, 0.05)});
  EXPECT_FALSE(o.holds);
  EXPECT_DOUBLE_EQ(o.figure, 0.0410);
  EXPECT_TRUE(o.in_band);
  EXPECT_TRUE(o.as_expected());
  // Fails by far more (a regression): still "fails", but outside the band, so not as documented.
  o = judge(c, {run("a", 10.0, 10.0)});
  EXPECT_FALSE(o.holds);
  EXPECT_FALSE(o.in_band);
  EXPECT_FALSE(o.as_expected());
  // Holds (a change towards the thesis): not as documented either.
  o = judge(c, {run("a", 0.030, 0.03)});
  EXPECT_TRUE(o.holds);
  EXPECT_FALSE(o.as_expected());
  // A diverged run (no summary) is an infinite figure.
  o = judge(c, {RunResult{"a", "", nullptr}});
  EXPECT_EQ(o.figure, std::numeric_limits<double>::infinity());
}

TEST(Claims, RatioIsTheFigureOfAComparisonAndWholeRunIsItsOwnWindow) {
  Claim c;
  c.check = "worse";
  c.runs = {"a"};
  c.than = "b";
  c.factor = 2.0;
  const ClaimOutcome o = judge(c, {run("a", 0.12, 1.0), run("b", 0.10, 1.0)});
  EXPECT_FALSE(o.holds);
  EXPECT_NEAR(o.figure, 1.2, 1e-12);
  EXPECT_NE(o.measured.find("whole run 1"), std::string::npos) << o.measured;  // printed beside the window

  Claim w;
  w.check = "bound";
  w.value = 0.25;
  w.whole_run = true;
  const ClaimOutcome ow = judge(w, {run("a", 0.09, 2.9)});
  EXPECT_FALSE(ow.holds);
  EXPECT_DOUBLE_EQ(ow.figure, 2.9);
}

std::string write(const std::string& text) {
  const std::string dir = "test_scratch/claims_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/experiment.yaml";
  std::ofstream(path) << text;
  return path;
}

const char* kHead = R"(id: "x"
title: "t"
plot: mrac_siso
kind: mrac_5_4
conditions:
  - {what: sampling rate, value: "continuous", source: chosen, why: "w"}
  - {what: law integration, value: "RK4", source: chosen, why: "w"}
runs:
  - {label: "with theta_g", with_theta_g: true}
claims:
  - text: "c"
    check: bound
    value: 0.25
)";

TEST(Claims, FileRules) {
  // No judging window anywhere.
  EXPECT_THROW(load_experiment(write(std::string(kHead) + "    expected: holds\n")), std::invalid_argument);
  const std::string window =
      "    conditions: [{what: judging window, value: \"t >= 2 s\", source: chosen, why: \"w\"}]\n";
  const Experiment ok = load_experiment(write(std::string(kHead) + window + "    expected: holds\n"));
  EXPECT_EQ(claim_conditions(ok, 0).size(), 3u);
  // A documented failure without a band.
  EXPECT_THROW(load_experiment(write(std::string(kHead) + window + "    expected: fails\n")),
               std::invalid_argument);
  const Experiment band =
      load_experiment(write(std::string(kHead) + window + "    expected: fails\n    band: [2.5, .inf]\n"));
  EXPECT_TRUE(band.claims[0].has_band);
  EXPECT_EQ(band.claims[0].band_high, std::numeric_limits<double>::infinity());
  // An unknown source.
  std::string bad = std::string(kHead) + window + "    expected: holds\n";
  bad.replace(bad.find("source: chosen"), 14, "source: wished");
  EXPECT_THROW(load_experiment(write(bad)), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::launch
