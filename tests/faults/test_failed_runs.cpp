// A run that goes wrong says so, fast: `ntv launch` exits non-zero with summary.json "success": false and a
// "failure" naming why; a scenario that cannot run is refused before any node starts, with
// "file:line: key: what" and no run folder.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "launched_run.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ntvarm::testing::ChildProcess;
using ntvarm::testing::domain;
using ntvarm::testing::launch;
using ntvarm::testing::Launched;
using ntvarm::testing::read_text;

// The plant's torque limit of 10 N m: the adaptive law asks for more than 10 times that at once, so its
// commands are refused. Each refusal is now a missed period at once (the plant holds after hold_after of
// them), where it used to wait out the 0.2 s lockstep timeout: 94 of 1000 steps in 50 s.
TEST(FailedRuns, RefusedCommandsInLockstepFailFastAndSayWhy) {
  const Launched l = launch("torque_limit", read_text(NTVARM_SCENARIOS_DIR "/default.yaml"), 80,
                            {"--set", "plant.torque_limit=10"});
  ASSERT_TRUE(l.summary.is_object()) << read_text(l.dir + "_in/launch.out");
  const json& s = l.summary;
  const json& p = s["plant"];
  std::printf(
      "[ faults   ] torque_limit=10: %llu of 5000 steps in %.2f s (plant), %llu commands refused, "
      "failure: %s\n",
      p["steps"].get<unsigned long long>(), p["wall_time_s"].get<double>(),
      p["rejected"]["out_of_limits"].get<unsigned long long>(), s["failure"].get<std::string>().c_str());
  EXPECT_EQ(l.exit, 1);
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_EQ(p["steps"], 5000);  // the run went to its end (holding), it did not crawl
  EXPECT_GT(p["rejected"]["out_of_limits"].get<std::uint64_t>(), 0u);
  // No lockstep timeout was waited for a refused command: 5000 timeouts would be 1000 s.
  EXPECT_LT(p["wall_time_s"].get<double>(), 30.0);
  const std::string failure = s["failure"];
  EXPECT_NE(failure.find("commands of the active source rejected (out_of_limits "), std::string::npos)
      << failure;
  EXPECT_NE(failure.find("the plant's safe hold engaged"), std::string::npos) << failure;
}

struct Refused {
  int exit = -1;
  std::string output;
  bool run_folder = false;
};

Refused launch_refused(const std::string& name, const std::string& text, const std::string& set = "") {
  const std::string dir = "test_scratch/refused_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir + "_in");
  const std::string file = dir + "_in/" + name + ".yaml";
  std::ofstream(file) << text;
  const std::string extra = set.empty() ? "" : " --set '" + set + "'";
  ChildProcess p("/bin/sh",
                 {"-c", "exec bin/ntv launch " + file + " --run-dir " + dir + " --domain " + domain(81) +
                            " --no-plot --quiet" + extra + " 2>&1"},
                 dir + "_in/out.txt");
  Refused r;
  r.exit = p.wait_for(std::chrono::seconds(30));
  r.output = read_text(dir + "_in/out.txt");
  r.run_folder = fs::exists(dir);
  return r;
}

// A valid URDF chain of `joints` revolute joints (issue 19 tried 200): more than the messages carry.
std::string chain_urdf(int joints) {
  fs::create_directories("test_scratch");
  const std::string path = fs::absolute("test_scratch/chain" + std::to_string(joints) + "_" +
                                        std::to_string(::getpid()) + ".urdf");
  std::ofstream out(path);
  out << "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  for (int i = 1; i <= joints; ++i) {
    out << "<link name=\"l" << i << "\"><inertial><mass value=\"1\"/><origin xyz=\"0.1 0 0\"/>"
        << "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" "
           "iyz=\"0\"/></inertial></link>\n"
        << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1 << "\"/><child link=\"l"
        << i << "\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>"
        << "<limit effort=\"100\" velocity=\"10\" lower=\"-3\" upper=\"3\"/></joint>\n";
  }
  out << "</robot>\n";
  return path;
}

TEST(FailedRuns, BadScenariosAreRefusedBeforeAnyNodeStarts) {
  const std::string base = read_text(NTVARM_SCENARIOS_DIR "/default.yaml");
  struct Case {
    std::string name, text, set, expected;
  };
  const auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  // default.yaml: dt on line 7, the trajectory on 15, the recorder on 16-17, 17 lines in all.
  const std::vector<Case> cases = {
      {"huge_dt", edit("dt: 0.002", "dt: 1e308"), "", ":7: dt: 1e+308 s is longer than the duration (10 s)"},
      {"dt_over_duration", edit("dt: 0.002", "dt: 20"), "",
       ":7: dt: 20 s is longer than the duration (10 s)"},
      {"frequency", edit("frequency: 0.5", "frequency: 1e308"), "",
       ":15: controller.trajectory: the reference's position of joint 1 at t = 0 s is "},
      {"duplicate_key", base + "dt: 0.001\n", "", ":18: dt: duplicate key (first at line 7"},
      {"regex", edit("  compression: zstd", "  topics: \"([\"\n  compression: zstd"), "",
       ":17: recorder.topics: invalid regular expression '(['"},
      {"duplicate_name",
       edit("  trajectory", "    - {name: adaptive, type: pd_gravity, params: {kp: 1, kv: 1}}\n  trajectory"),
       "", ":15: controller.controllers[1].name: duplicate controller name 'adaptive'"},
      {"binary_state", base + "initial_controller_state: /bin/sh\n", "",
       ":18: initial_controller_state: /bin/sh:1: not a saved adaptive state"},
      {"amplitude", edit("amplitude: 1,", "amplitude: 1e308,"), "",
       ":15: controller.trajectory: the reference's velocity of joint 1 at t = 0 s is inf"},
      {"q0", base + "plant: {q0: [1e308, 0]}\n", "", ":18: plant.q0[0]: 1e+308 is beyond +-1000 rad"},
      {"joints200", edit("robot: thesis2link", "robot: " + chain_urdf(200)), "", ":6: robot: "},
      {"cycle", edit("robot: thesis2link", "robot: " NTVARM_SCENARIOS_DIR "/../robots/test/cycle.urdf"), "",
       ":6: robot: "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto started = std::chrono::steady_clock::now();
    const Refused r = launch_refused(c.name, c.text, c.set);
    // A parse: well under a second here. The URDF cycle used to grow to 1.35 GB in 10 s, then bad_alloc.
    EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));
    EXPECT_EQ(r.exit, 2) << r.output;
    EXPECT_NE(r.output.find("ntv launch: scenario refused: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.name + ".yaml" + c.expected), std::string::npos) << r.output;
    EXPECT_FALSE(r.run_folder) << "a run folder was made: nodes may have started";
    EXPECT_EQ(r.output.find("[plant]"), std::string::npos) << r.output;
    if (c.name == "cycle") {
      EXPECT_NE(r.output.find("the links form a cycle"), std::string::npos) << r.output;
    }
    if (c.name == "joints200") {
      EXPECT_NE(r.output.find(": 200 moving joints, more than the 16 a robot may have"), std::string::npos)
          << r.output;
    }
  }
}

// Finite inputs whose dynamics overflow: the JSON still parses (null where a number overflowed, "finite":
// false) and the exit code says it failed.
TEST(FailedRuns, DynamicsJsonHoldsNoNonFiniteNumber) {
  const std::string out = "test_scratch/dynamics_" + std::to_string(::getpid()) + ".json";
  fs::create_directories("test_scratch");
  ChildProcess p("bin/ntv", {"dynamics", "--qd", "1e200,0", "--json"}, out);
  EXPECT_EQ(p.wait_for(std::chrono::seconds(30)), 1);
  const json j = json::parse(read_text(out), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << read_text(out);
  EXPECT_FALSE(j["finite"].get<bool>());
  EXPECT_TRUE(j["tau"][0].is_null()) << j.dump();  // the damping-free arm: tau holds qd^2 terms
  EXPECT_TRUE(j["G"][0].is_number());              // gravity does not depend on qd
}

}  // namespace
