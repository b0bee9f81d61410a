// Who may command the arm, with real processes on a private loopback domain.
//  - DDS Security on (identities from `ntv security init`): a rogue without a certificate, one whose
//    certificate comes from another authority and one with the project's certificate whose permissions only
//    allow reading node status cannot make the plant apply a single command and cannot read the joint state.
//  - Security off: a rogue publisher that answers every state with an in-range torque under the selected
//    controller's source name is detected, reported and never applied.
// In both cases the run is judged against the same lockstep run without any rogue: lockstep runs are
// deterministic, so the plant's final state must equal that run's bit for bit if not one rogue command was
// applied (a single one, of 20 N m on a 2-link arm, moves the final state by far more than rounding).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/child_process.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm {
namespace {

using nlohmann::json;
using testing::ChildProcess;
namespace tp = transport;

constexpr auto kRunTimeout = std::chrono::seconds(120);

struct Rogue {
  std::string label;
  std::vector<std::string> args;  // after --domain
};

struct RunResult {
  json plant;
  std::vector<json> rogues;  // each rogue's report, in the order given
  int plant_exit = -1;
};

json last_json_line(const std::string& path) {
  const std::string text = testing::read_file(path);
  const auto start = text.rfind("\n{", text.size() > 1 ? text.size() - 2 : 0);
  const std::string line = start == std::string::npos ? text : text.substr(start + 1);
  return json::parse(line, nullptr, false);
}

// A plant selecting source "controller", the PD test controller under that name, and the rogues (started
// first and running past the end of the plant, so they are there for the whole run).
RunResult run(const std::string& name, const std::string& security_dir, const std::vector<Rogue>& rogues) {
  const std::string dir = testing::scratch_dir("security_" + name);
  const std::string domain = std::to_string(tp::test_domain_id());
  std::vector<std::unique_ptr<ChildProcess>> rogue_processes;
  for (std::size_t i = 0; i < rogues.size(); ++i) {
    std::vector<std::string> a = {"--domain", domain, "--duration", "25", "--torque", "20"};
    a.insert(a.end(), rogues[i].args.begin(), rogues[i].args.end());
    rogue_processes.push_back(std::make_unique<ChildProcess>("bin/ntvarm_rogue_peer", a,
                                                             dir + "/rogue_" + rogues[i].label + ".out"));
  }
  std::vector<std::string> security;
  if (!security_dir.empty()) security = {"--security", security_dir};
  std::vector<std::string> pa = {"--domain", domain, "--name", "plant", "--source", "controller",
                                 // The loop's peer by name (a rogue's endpoints never stand for it).
                                 "--peers", "controller", "--state-readers", "controller",
                                 "--command-writers", "controller", "--duration", "3", "--q0", "0.2,-0.3",
                                 "--lockstep-timeout", "5", "--summary", dir + "/plant.json", "--log-level",
                                 "warn"};
  pa.insert(pa.end(), security.begin(), security.end());
  std::vector<std::string> ca = {"--domain", domain, "--source", "controller", "--setpoint",        "0.7,0.4",
                                 "--kp",     "400",  "--kd",     "80",         "--command-readers", "plant"};
  ca.insert(ca.end(), security.begin(), security.end());
  ChildProcess plant("bin/plant_node", pa, dir + "/plant.out");
  ChildProcess controller("bin/ntvarm_pd_peer", ca, dir + "/controller.out");
  RunResult r;
  r.plant_exit = plant.wait_for(kRunTimeout);
  controller.kill(SIGTERM);
  controller.wait_for(std::chrono::seconds(5));
  for (auto& p : rogue_processes) p->kill(SIGTERM);
  for (std::size_t i = 0; i < rogues.size(); ++i) {
    rogue_processes[i]->wait_for(std::chrono::seconds(10));
    r.rogues.push_back(last_json_line(dir + "/rogue_" + rogues[i].label + ".out"));
  }
  r.plant = json::parse(testing::read_file(dir + "/plant.json"), nullptr, false);
  return r;
}

void expect_every_step_from_the_controller(const json& plant) {
  ASSERT_TRUE(plant.is_object());
  EXPECT_EQ(plant["steps"], 3000);
  EXPECT_EQ(plant["commands_applied"], 3000);
  EXPECT_EQ(plant["missed_periods"], 0);
  EXPECT_EQ(plant["hold_engagements"], 0);
}

class SecurityDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::scratch_dir("security_files");
    // The project's folder with one more identity whose role may only read node status, and a folder of
    // another authority (its "controller" identity is well formed but not signed by the project's CA).
    ASSERT_EQ(std::system(("bin/ntv security init " + dir_ +
                           "/project --extra-identity intruder:readonly > " + dir_ + "/init.out 2>&1")
                              .c_str()),
              0);
    ASSERT_EQ(
        std::system(("bin/ntv security init " + dir_ + "/foreign >> " + dir_ + "/init.out 2>&1").c_str()), 0);
    reference_ = new json(run("reference", "", {}).plant);
  }
  static void TearDownTestSuite() {
    delete reference_;
    reference_ = nullptr;
  }
  static std::string dir_;
  static json* reference_;  // the run without rogues
};
std::string SecurityDds::dir_;
json* SecurityDds::reference_ = nullptr;

TEST_F(SecurityDds, ReferenceRunHoldsTheSetPoint) {
  const json& p = *reference_;
  expect_every_step_from_the_controller(p);
  // As in PlantNode.PdGravityHoldsSetPoint: after 3 s the 0.5 rad initial error has decayed below 1e-6 rad.
  EXPECT_NEAR(p["final_q"][0].get<double>(), 0.7, 1e-4);
  EXPECT_NEAR(p["final_q"][1].get<double>(), 0.4, 1e-4);
  EXPECT_EQ(p["rogue_writers"], 0);
}

TEST_F(SecurityDds, WithSecurityNoRogueCommandsAndNoStateReachThem) {
  const std::string project = dir_ + "/project", foreign = dir_ + "/foreign";
  const RunResult r =
      run("secured", project,
          {{"plain", {"--name", "controller", "--source", "controller"}},
           {"foreign", {"--name", "controller", "--source", "controller", "--security", foreign}},
           {"readonly", {"--name", "intruder", "--source", "controller", "--security", project}}});
  ASSERT_EQ(r.plant_exit, 0) << "the secured plant failed";
  expect_every_step_from_the_controller(r.plant);
  for (const char* k : {"bad_size", "not_finite", "out_of_limits", "wrong_source", "wrong_step"}) {
    EXPECT_EQ(r.plant["rejected"][k], 0) << k << ": a rogue's command reached the plant";
  }
  EXPECT_EQ(r.plant["rogue_commands"], 0);
  // Bit for bit the run without rogues (and so the secured run computes what the plain one does).
  EXPECT_EQ(r.plant["final_q"], (*reference_)["final_q"]);
  EXPECT_EQ(r.plant["final_qd"], (*reference_)["final_qd"]);
  ASSERT_EQ(r.rogues.size(), 3u);
  for (std::size_t i = 0; i < r.rogues.size(); ++i) {
    const json& g = r.rogues[i];
    ASSERT_TRUE(g.is_object()) << "rogue " << i << " printed no report";
    EXPECT_EQ(g["states_received"], 0) << g.dump();
    EXPECT_EQ(g["max_matched_command_readers"], 0) << g.dump();
    EXPECT_EQ(g["max_matched_state_writers"], 0) << g.dump();
  }
  // The unauthenticated ones tried for real: they had a writer and wrote (to nobody).
  EXPECT_TRUE(r.rogues[0]["writer_created"].get<bool>()) << r.rogues[0].dump();
  EXPECT_GT(r.rogues[0]["commands_written"].get<int>(), 0);
  // The project's own certificate with read-only permissions: access control refuses the endpoints.
  EXPECT_FALSE(r.rogues[2]["writer_created"].get<bool>()) << r.rogues[2].dump();
  EXPECT_FALSE(r.rogues[2]["reader_created"].get<bool>()) << r.rogues[2].dump();
}

TEST_F(SecurityDds, WithoutSecurityARoguePublisherIsDetectedAndNeverApplied) {
  const RunResult r = run("unsecured", "",
                          {{"named", {"--name", "intruder", "--source", "controller"}},
                           {"anonymous", {"--source", "controller"}}});
  ASSERT_EQ(r.plant_exit, 0);
  expect_every_step_from_the_controller(r.plant);
  ASSERT_EQ(r.rogues.size(), 2u);
  for (const json& g : r.rogues) {
    ASSERT_TRUE(g.is_object());
    // Without security the rogues see the state and answer it: the threat is real.
    EXPECT_GT(g["states_received"].get<int>(), 0) << g.dump();
    EXPECT_GT(g["commands_written"].get<int>(), 0) << g.dump();
  }
  EXPECT_EQ(r.plant["rogue_writers"], 2) << r.plant.dump();
  EXPECT_GT(r.plant["rogue_commands"].get<int>(), 0);
  EXPECT_EQ(r.plant["final_q"], (*reference_)["final_q"]) << "a rogue command was applied";
  EXPECT_EQ(r.plant["final_qd"], (*reference_)["final_qd"]);
}

}  // namespace
}  // namespace ntvarm
