// The sweep model without running anything: the file format, the grid's points and ids, metrics by key path,
// resume bookkeeping and sweep.csv.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ntvarm/launch/scenario.hpp"
#include "ntvarm/launch/scenario_overrides.hpp"
#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/launch/sweep_run.hpp"
#include "ntvarm/node/yaml_fields.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace ntvarm::launch;

const std::string kDir = NTVARM_SWEEP_TEST_DIR;

Sweep parse(const std::string& text) { return parse_sweep(text, "<test>", kDir); }

TEST(SweepFile, ExpandsValuesLinearAndLogRangesAndSeeds) {
  const Sweep s = parse(R"(
scenario: tracking.yaml
axes:
  - {name: kp, path: "controller.controllers[0].params.kp", values: [100, 400]}
  - {name: kv, path: "controller.controllers[0].params.kv", linear: {from: 10, to: 40, count: 4}}
  - {name: dt, path: dt, log: {from: 1e-4, to: 1e-2, count: 3}}
seeds: 2
metrics: ["tracking.rms_error[0]"]
)");
  ASSERT_EQ(s.axes.size(), 4u);
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"100", "400"}));
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"10", "20", "30", "40"}));
  // 10^-4, 10^-3, 10^-2: the ends exactly as written, the middle one pow(10, -3) (the text round-trips).
  EXPECT_EQ(std::stod(s.axes[2].values.front()), 1e-4);
  EXPECT_EQ(std::stod(s.axes[2].values[1]), std::pow(10.0, -3.0));
  EXPECT_EQ(std::stod(s.axes[2].values.back()), 1e-2);
  EXPECT_EQ(s.axes[3].name, "seed");
  EXPECT_EQ(s.axes[3].values, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(s.metrics[0].name, "tracking.rms_error[0]");
  EXPECT_EQ(point_count(s), 2u * 4u * 3u * 2u);
  EXPECT_EQ(s.scenario, (fs::path(kDir) / "tracking.yaml").lexically_normal().string());
}

TEST(SweepFile, PointIdsAreRowMajorWithTheFirstAxisSlowest) {
  const Sweep s = parse(R"(
scenario: tracking.yaml
set: ["duration=1"]
axes:
  - {name: a, path: x.a, values: [1, 2]}
  - {name: b, path: x.b, values: [p, q, r]}
)");
  const std::vector<SweepPoint> points = sweep_points(s);
  ASSERT_EQ(points.size(), 6u);
  // Written out by hand: id = index(a) * 3 + index(b).
  const std::vector<std::vector<std::string>> expected{{"1", "p"}, {"1", "q"}, {"1", "r"},
                                                       {"2", "p"}, {"2", "q"}, {"2", "r"}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].id, i);
    EXPECT_EQ(points[i].values, expected[i]);
  }
  EXPECT_EQ(points[4].overrides, (std::vector<std::string>{"duration=1", "x.a=2", "x.b=q"}));
  EXPECT_EQ(point_folder(4), "0004");
  EXPECT_THROW(sweep_point(s, 6), std::out_of_range);
}

TEST(SweepFile, CasesCarryTheirOverridesAndListValuesBecomeFlowYaml) {
  const Sweep s = parse(R"(
scenario: tracking.yaml
axes:
  - name: law
    cases:
      - {name: pd, set: ["a=1", "b=2"]}
      - {label: "computed torque"}
  - {name: q0, path: plant.q0, values: [[0, 0], [0.5, 0]]}
)");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"pd", "computed torque"}));
  const SweepPoint p = sweep_point(s, 1);
  EXPECT_EQ(p.overrides, (std::vector<std::string>{"a=1", "b=2", "plant.q0=[0.5, 0]"}));
  EXPECT_EQ(sweep_point(s, 2).overrides, (std::vector<std::string>{"plant.q0=[0, 0]"}));
}

TEST(SweepFile, MalformedFilesAreRefusedWithTheKey) {
  const auto refused = [](const std::string& text, const std::string& needle) {
    try {
      parse(text);
    } catch (const ntvarm::YamlError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << text;
  };
  refused("axes: [{path: dt, values: [1]}]", "scenario");
  refused("scenario: nope.yaml\naxes: [{path: dt, values: [1]}]", "no file");
  refused("scenario: tracking.yaml\naxes: []", "at least one axis");
  refused("scenario: tracking.yaml\naxes: [{path: dt}]", "exactly one of");
  refused("scenario: tracking.yaml\naxes: [{path: dt, values: [1], linear: {from: 0, to: 1, count: 2}}]",
          "exactly one of");
  refused("scenario: tracking.yaml\naxes: [{path: dt, log: {from: 0, to: 1, count: 2}}]", "log range");
  refused("scenario: tracking.yaml\naxes: [{path: dt, linear: {from: 0, to: 1, count: 0}}]", "count");
  refused("scenario: tracking.yaml\naxes: [{path: dt, values: [1]}, {path: dt, values: [2]}]", "two axes");
  refused("scenario: tracking.yaml\naxes: [{path: dt, values: [1]}]\nmetrics: [{path: x, reduce: median}]",
          "reduce");
  refused("scenario: tracking.yaml\naxes: [{path: dt, values: [1]}]\nplots: [{metric: e, x: dt}]",
          "no metric");
  refused(
      "scenario: tracking.yaml\naxes: [{path: dt, values: [1]}]\nmetrics: [e]\nplots: [{metric: e, x: q}]",
      "no axis");
  refused("scenario: tracking.yaml\naxes: [{path: dt, values: [1]}]\nexecutor: pbs", "local or slurm");
  refused("scenario: tracking.yaml\naxes: [{path: dt, values: [1]}]\nfoo: 1", "unknown key");
}

TEST(SweepMetrics, KeyPathsAndReductions) {
  const json summary = json::parse(R"({"success": true, "tracking": {"max_abs_error": [0.5, 2.0],
      "finite": true, "bad": [1.0, null]}, "runs": [{"x": 3}]})");
  EXPECT_EQ(value_at(summary, "tracking.max_abs_error[1]"), 2.0);
  EXPECT_EQ(value_at(summary, "runs[0].x"), 3);
  EXPECT_TRUE(value_at(summary, "tracking.nothing").is_null());
  EXPECT_TRUE(value_at(summary, "tracking.max_abs_error[2]").is_null());
  EXPECT_TRUE(value_at(summary, "success.deeper").is_null());
  EXPECT_EQ(metric_value(summary, {"m", "tracking.max_abs_error", "max"}), 2.0);
  EXPECT_EQ(metric_value(summary, {"m", "tracking.max_abs_error", "min"}), 0.5);
  EXPECT_EQ(metric_value(summary, {"m", "tracking.max_abs_error", "mean"}), 1.25);
  EXPECT_EQ(metric_value(summary, {"m", "tracking.max_abs_error", "sum"}), 2.5);
  // A joint without a number (diverged) leaves the reduction unknown rather than smaller.
  EXPECT_TRUE(metric_value(summary, {"m", "tracking.bad", "max"}).is_null());
  EXPECT_EQ(metric_value(summary, {"m", "success", ""}), true);
  EXPECT_EQ(csv_cell(metric_value(summary, {"m", "tracking.max_abs_error", ""})), "[0.5,2.0]");
  EXPECT_EQ(csv_cell(json(0.1)), "0.1");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
  EXPECT_EQ(array_ranges({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
}

// Resume bookkeeping: a point is done only with a record of the same overrides and base scenario whose
// status agrees with its run's summary.json.
TEST(SweepResume, PointDoneChecksTheRecordAgainstTheSummary) {
  const Sweep s = parse("scenario: tracking.yaml\naxes: [{name: kp, path: k, values: [1, 2]}]\nmetrics: [x]");
  const std::string out = "test_scratch/sweep_model_" + std::to_string(::getpid());
  fs::remove_all(out);
  const SweepPoint p = sweep_point(s, 1);
  const std::string dir = out + "/points/0001";
  fs::create_directories(dir + "/run");
  const std::string digest = scenario_digest(s.scenario);
  EXPECT_FALSE(point_done(dir, p, digest));  // nothing there
  PointRecord r{1, "ok", "", p.overrides, digest, 1.0};
  std::ofstream(dir + "/point.json") << to_json(r).dump();
  EXPECT_FALSE(point_done(dir, p, digest));  // no summary.json
  std::ofstream(dir + "/run/summary.json") << R"({"success": false, "failure": "x", "x": 7})";
  EXPECT_FALSE(point_done(dir, p, digest));  // the summary disagrees with the record
  std::ofstream(dir + "/run/summary.json") << R"({"success": true, "x": 7})";
  EXPECT_TRUE(point_done(dir, p, digest));
  EXPECT_FALSE(point_done(dir, sweep_point(s, 0), digest));  // another point's overrides
  EXPECT_FALSE(point_done(dir, p, "0000000000000000"));      // another base scenario
  r.status = "error";
  std::ofstream(dir + "/point.json") << to_json(r).dump();
  EXPECT_FALSE(point_done(dir, p, digest));  // a lost point runs again

  // sweep.csv: point 0 has no result, point 1 its metric.
  r.status = "ok";
  std::ofstream(dir + "/point.json") << to_json(r).dump();
  EXPECT_EQ(sweep_csv(s, out),
            "point,kp,x,status,error,run\n0,1,,missing,no result,\n1,2,7,ok,,points/0001/run\n");
  EXPECT_EQ(points_to_run(s, out, false), (std::vector<std::size_t>{0}));
  fs::remove_all(out);
}

// The sweeps the repository ships parse, and every point's scenario (base file plus the point's overrides)
// is accepted, so none of them has a point refused by a typo (tests/sweep/failing.yaml refuses one on
// purpose).
TEST(SweepFile, TheShippedSweepsHaveNoRefusedPoint) {
  const std::string root = NTVARM_SOURCE_DIR;
  for (const std::string& file :
       {root + "/experiments/league/league.yaml", root + "/experiments/sweeps/step_rate.yaml",
        root + "/tests/sweep/gains.yaml", root + "/bench/bench_sweep_long.yaml"}) {
    const Sweep s = load_sweep(file);
    for (const SweepPoint& p : sweep_points(s)) {
      YAML::Node doc = ntvarm::load_yaml_file(s.scenario);
      EXPECT_NO_THROW({
        apply_overrides(doc, p.overrides);
        parse_scenario(doc, s.scenario, fs::path(s.scenario).parent_path().string());
      }) << file
         << " point " << p.id;
    }
  }
}

// The example in docs/sweeps.md is a sweep file this parser accepts (its scenario resolved here).
TEST(SweepFile, TheDocumentedExampleParses) {
  std::ifstream in(std::string(NTVARM_SOURCE_DIR) + "/docs/sweeps.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t start = doc.find("```yaml\n");
  ASSERT_NE(start, std::string::npos);
  const std::size_t end = doc.find("```", start + 8);
  const Sweep s = parse(doc.substr(start + 8, end - start - 8));
  EXPECT_EQ(s.name, "gains");
  EXPECT_EQ(s.axes.size(), 5u);  // kp, kv, dt, law, seed
  EXPECT_EQ(point_count(s), 3u * 4u * 3u * 2u * 2u);
  EXPECT_EQ(s.plots.size(), 2u);
  EXPECT_EQ(s.slurm.options, (std::vector<std::string>{"--mem=500M"}));
}

}  // namespace
