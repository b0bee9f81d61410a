// Every thesis experiment in one command: `ntv experiment all` completes, each claim comes out as documented
// in its experiment file (holds, or the documented non-reproduction), the summaries say so, and every
// experiment drew figures that decode and are not blank.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "child_process.hpp"
#include "ntvarm/launch/experiment.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExperiments = std::string(NTVARM_SOURCE_DIR) + "/experiments";

// One test, not a fixture with several: ctest runs every discovered test in its own process, so a shared
// set-up would run all experiments once per test.
TEST(Experiments, AllCompleteInUnderSixMinutesAsDocumentedWithFigures) {
  const std::string output = "test_scratch/experiments_" + std::to_string(::getpid());
  fs::remove_all(output);
  fs::create_directories("test_scratch");
  const auto started = std::chrono::steady_clock::now();
  ntvarm::testing::ChildProcess run(
      "bin/ntv", {"experiment", "all", "--output", output}, output + ".out",
      {"NTVARM_DOMAIN_ID=" + std::to_string(ntvarm::transport::test_domain_id())});
  const int exit_code = run.wait_for(std::chrono::minutes(14));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("ntv experiment all: %.1f s\n", wall_s);
  EXPECT_EQ(exit_code, 0) << std::ifstream(output + ".out").rdbuf();
  EXPECT_LT(wall_s,
            360.0);  // the budget is ~3 min (measured 2 min 40 s under load): twice that for a loaded suite

  int experiments = 0;
  for (const auto& entry : fs::directory_iterator(kExperiments)) {
    if (!fs::exists(entry.path() / "experiment.yaml")) continue;
    ++experiments;
    const ntvarm::launch::Experiment e =
        ntvarm::launch::load_experiment((entry.path() / "experiment.yaml").string());
    const fs::path dir = fs::path(output) / e.id;
    std::ifstream in(dir / "summary.json");
    ASSERT_TRUE(in) << e.id;
    const json s = json::parse(in);
    EXPECT_TRUE(s["runs_completed"].get<bool>()) << e.id;
    ASSERT_EQ(s["claims"].size(), e.claims.size()) << e.id;
    for (std::size_t i = 0; i < e.claims.size(); ++i) {
      const json& c = s["claims"][i];
      const std::string what =
          e.id + ": " + c["text"].get<std::string>() + " -- " + c["measured"].get<std::string>();
      // Each claim's outcome: holds or fails as the file says, and a documented failure inside its band (a
      // failure that got worse or better is noticed).
      EXPECT_EQ(c["holds"].get<bool>(), e.claims[i].expected_to_hold) << what;
      if (e.claims[i].has_band) {
        EXPECT_TRUE(c["in_band"].get<bool>()) << what;
      }
      EXPECT_EQ(e.claims[i].has_band, c.contains("band")) << what;
      EXPECT_TRUE(c["as_expected"].get<bool>()) << what;
      // The summary names the setting the claim was judged in, each part with its source.
      std::set<std::string> named;
      for (const json& k : c["conditions"]) {
        named.insert(k["what"].get<std::string>());
        EXPECT_FALSE(k["source"].get<std::string>().empty()) << what;
      }
      for (const char* needed : {"sampling rate", "law integration", "judging window"})
        EXPECT_TRUE(named.contains(needed)) << what << ": no " << needed;
    }
    std::vector<std::string> pngs;
    for (const auto& f : fs::directory_iterator(dir)) {
      if (f.path().extension() == ".png") pngs.push_back(f.path().string());
    }
    ASSERT_FALSE(pngs.empty()) << e.id << ": no figure";
    std::string cmd =
        "/usr/bin/python3 '" + std::string(NTVARM_SOURCE_DIR) + "/scripts/plot_experiment.py' --check";
    for (const auto& p : pngs) cmd += " '" + p + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << e.id;
  }
  EXPECT_EQ(experiments, 9);  // 5.1, 5.3, 5.4, 6.5.1 - 6.5.5, 7.5
}

}  // namespace

namespace {

// The short league (slow and fast, 3 s): every controller runs on both conditions and the table is complete.
TEST(League, ShortVersionWritesTheCompleteTable) {
  const std::string out = "test_scratch/league_" + std::to_string(::getpid());
  fs::remove_all(out);
  fs::create_directories(out);
  ntvarm::testing::ChildProcess run(
      "bin/ntv", {"compare", "--short", "--no-plot", "--output", out}, out + ".out",
      {"NTVARM_DOMAIN_ID=" + std::to_string(ntvarm::transport::test_domain_id(7))});
  ASSERT_EQ(run.wait_for(std::chrono::minutes(5)), 0) << std::ifstream(out + ".out").rdbuf();
  // Each row's outcome, as measured over the 6 s league (docs/results/league-2026-12-14.md) and judged the
  // same way ("stable": completed, every command applied, max |e| < 1 rad after the transient). On the
  // slow path every law holds the arm; on the fast one PD + gravity lags by more than 1 rad, and the
  // adaptive laws with high adaptation gains (robot MRAC, Slotine-Li, the thesis's law) diverge at 1 kHz.
  const std::map<std::string, std::pair<bool, bool>> expected = {
      // controller -> (slow, fast) stable
      {"PD + gravity (4.1)", {true, false}},
      {"computed torque, 20 % wrong model (4.3)", {true, true}},
      {"variable structure (4.4)", {true, true}},
      {"robot MRAC (5.27)", {true, false}},
      {"Slotine-Li (4.16-4.17)", {true, false}},
      {"performance-based adaptive (6.12-6.13)", {true, false}},
      {"self-tuning computed torque + LS estimator (7.2)", {true, true}},
  };
  std::ifstream md(out + "/league/league.md");
  std::string line;
  int tables = 0, rows = 0;
  while (std::getline(md, line)) {
    if (line.rfind("## ", 0) == 0) ++tables;
    if (line.rfind("| ", 0) != 0 || line.find("| controller |") != std::string::npos ||
        line.rfind("| ---", 0) == 0)
      continue;
    ++rows;
    const std::string controller = line.substr(2, line.find(" |") - 2);
    const auto it = expected.find(controller);
    ASSERT_NE(it, expected.end()) << "unknown row: " << line;
    const bool want = tables == 1 ? it->second.first : it->second.second;
    EXPECT_EQ(line.ends_with("| yes |"), want) << (tables == 1 ? "slow: " : "fast: ") << line;
  }
  EXPECT_EQ(tables, 2);
  EXPECT_EQ(rows, 14);  // 7 controllers x 2 conditions
  EXPECT_TRUE(fs::exists(out + "/league/league.html"));
}

}  // namespace
