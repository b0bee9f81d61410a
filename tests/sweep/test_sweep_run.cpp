// `ntv sweep` end to end with the local executor: failing points become rows and the sweep goes on; a sweep
// killed halfway resumes with only the missing points; the figures are drawn.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ntvarm::testing::ChildProcess;
using ntvarm::testing::read_file;

const std::string kDir = NTVARM_SWEEP_TEST_DIR;

std::string scratch(const std::string& name) {
  const std::string dir =
      fs::absolute("test_scratch/sweep_" + name + "_" + std::to_string(::getpid())).string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A CSV line split into fields (quoted fields may hold commas and doubled quotes).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// sweep.csv as one map per row, column name -> text.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = fields(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// Processes whose command line names this sweep folder (its point processes). The regex's "( |$)" keeps the
// shell that runs pgrep from matching itself.
int processes_of(const std::string& folder) {
  const std::string cmd =
      "pgrep -c -f -- '--output " + folder + "( |$)' > " + folder + ".pgrep; cat " + folder + ".pgrep";
  FILE* p = ::popen(cmd.c_str(), "r");
  int count = 0;
  if (p != nullptr) {
    if (std::fscanf(p, "%d", &count) != 1) count = 0;
    ::pclose(p);
  }
  return count;
}

std::size_t records(const std::string& out) {
  std::size_t n = 0;
  if (!fs::exists(out + "/points")) return 0;
  for (const auto& e : fs::directory_iterator(out + "/points")) n += fs::exists(e.path() / "point.json");
  return n;
}

// `ntv sweep ARGS` with stdout and stderr (the progress lines) in `log`.
std::unique_ptr<ChildProcess> ntv_sweep(std::vector<std::string> args, const std::string& log) {
  args.insert(args.begin(), {"-c", "exec \"$0\" \"$@\" 2>&1", "bin/ntv", "sweep"});
  return std::make_unique<ChildProcess>("/bin/sh", args, log);
}

TEST(SweepRun, FailingPointsAreRowsWithStatusAndErrorAndTheSweepGoesOn) {
  const std::string out = scratch("failing");
  const auto run = ntv_sweep({kDir + "/failing.yaml", "--output", out, "--no-plot", "-j", "2"}, out + ".out");
  ASSERT_EQ(run->wait_for(std::chrono::minutes(3)), 0) << read_file(out + ".out");
  const auto rows = read_csv(out + "/sweep.csv");
  ASSERT_EQ(rows.size(), 5u) << read_file(out + "/sweep.csv");
  std::map<std::string, std::map<std::string, std::string>> by_case;
  for (const auto& r : rows) by_case[r.at("case")] = r;
  EXPECT_EQ(by_case["good"]["status"], "ok");
  EXPECT_EQ(by_case["good"]["error"], "");
  EXPECT_EQ(by_case["good_again"]["status"], "ok");
  // The 45 degree step at 500 Hz with 1/alpha = 10 diverges (Section 6.5.1): the row says what the run's
  // summary.json says (success and failure), and the metric shows the divergence (or is empty if not finite).
  const auto& diverged = by_case["diverges"];
  const json summary = json::parse(read_file(out + "/" + diverged.at("run") + "/summary.json"));
  EXPECT_EQ(diverged.at("status"), summary.at("success").get<bool>() ? "ok" : "failed");
  EXPECT_EQ(diverged.at("error"), summary.value("failure", ""));
  if (!diverged.at("e_max").empty()) {
    EXPECT_GT(std::stod(diverged.at("e_max")), 1e3);
  }
  EXPECT_EQ(by_case["node_dies"]["status"], "failed");
  EXPECT_NE(by_case["node_dies"]["error"].find("controller"), std::string::npos)
      << by_case["node_dies"]["error"];
  EXPECT_EQ(by_case["bad_value"]["status"], "refused");
  EXPECT_NE(by_case["bad_value"]["error"].find("dt"), std::string::npos) << by_case["bad_value"]["error"];
  EXPECT_EQ(by_case["bad_value"]["run"], "");
  // The good runs have their metric; PD + gravity on a 1 rad sine stays well inside 1 rad of error.
  ASSERT_FALSE(by_case["good"]["e_max"].empty());
  EXPECT_LT(std::stod(by_case["good"]["e_max"]), 1.0);
}

TEST(SweepRun, ResumeAfterAKillRunsOnlyTheMissingPoints) {
  const std::string out = scratch("resume");
  const std::vector<std::string> args{kDir + "/gains.yaml", "--output", out, "-j", "2"};
  {
    std::vector<std::string> first = args;
    first.push_back("--no-plot");
    const auto run = ntv_sweep(first, out + ".first");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (records(out) < 4 && run->running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(run->running()) << "the sweep ended before it was killed: " << read_file(out + ".first");
    run->kill(SIGKILL);
    run->wait_for(std::chrono::seconds(5));
  }
  // Its point processes stop too (they get SIGTERM when the sweep dies) and leave no record.
  for (int i = 0; i < 200 && processes_of(out) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(processes_of(out), 0);
  std::map<std::string, std::string> done;  // folder -> point.json as it was
  for (const auto& e : fs::directory_iterator(out + "/points")) {
    if (fs::exists(e.path() / "point.json")) done[e.path().filename()] = read_file(e.path() / "point.json");
  }
  ASSERT_GE(done.size(), 4u);
  ASSERT_LT(done.size(), 12u) << "the kill came after the end";

  const auto again = ntv_sweep(args, out + ".second");
  ASSERT_EQ(again->wait_for(std::chrono::minutes(3)), 0) << read_file(out + ".second");
  const std::string log = read_file(out + ".second");
  EXPECT_NE(log.find(std::to_string(done.size()) + " done already, " + std::to_string(12 - done.size()) +
                     " to run"),
            std::string::npos)
      << log;
  const std::string counts = std::to_string(12 - done.size()) + " ran, " + std::to_string(done.size());
  EXPECT_NE(log.find(counts + " skipped as done"), std::string::npos) << log;
  for (const auto& [folder, record] : done) {
    EXPECT_EQ(read_file(out + "/points/" + folder + "/point.json"), record) << folder << " ran again";
  }
  const auto rows = read_csv(out + "/sweep.csv");
  ASSERT_EQ(rows.size(), 12u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].at("point"), std::to_string(i));
    EXPECT_EQ(rows[i].at("status"), "ok") << rows[i].at("error");
    EXPECT_FALSE(rows[i].at("e_max").empty());
    EXPECT_EQ(rows[i].at("success"), "true");
  }
  // Larger kp with the same kv tracks better: under PD plus gravity the error is driven by the inertial
  // torque of the 0.5 Hz path (M(q) q_d'' + V q_d'), far below the loop's natural frequency, so it falls
  // about as 1/kp.
  EXPECT_LT(std::stod(rows[8].at("e_max")), std::stod(rows[0].at("e_max")));  // kp 1600 vs 100, kv 10

  // The figures the sweep file asks for, not blank.
  for (const char* png : {"sweep_e_max_kp_kv.png", "sweep_e1_rms_kv.png"}) {
    ASSERT_TRUE(fs::exists(out + "/" + png)) << png;
    const std::string check = "/usr/bin/python3 -c \"import matplotlib.image as m, sys; a = m.imread('" +
                              out + "/" + png + "'); sys.exit(0 if a.std() > 0.01 else 1)\"";
    EXPECT_EQ(std::system(check.c_str()), 0) << png;
  }
  // A third run finds everything done.
  const auto third = ntv_sweep(args, out + ".third");
  ASSERT_EQ(third->wait_for(std::chrono::minutes(1)), 0);
  EXPECT_NE(read_file(out + ".third").find("12 done already, 0 to run"), std::string::npos)
      << read_file(out + ".third");
}

}  // namespace
