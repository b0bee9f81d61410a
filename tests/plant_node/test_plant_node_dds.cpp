// The plant node over DDS with a PD-plus-gravity controller in another process (loopback, private domain).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "../support/child_process.hpp"
#include "../support/realtime_privilege.hpp"
#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm {
namespace {

using nlohmann::json;
using testing::ChildProcess;
namespace tp = transport;

constexpr auto kRunTimeout = std::chrono::seconds(90);

std::string domain_arg() { return std::to_string(tp::test_domain_id()); }

json run_plant_with_peer(const std::vector<std::string>& plant_args,
                         const std::vector<std::string>& peer_args, const std::string& name) {
  const std::string dir = testing::scratch_dir(name);
  const std::string domain = domain_arg();
  // Each waits for the other by name, as the launcher's nodes do.
  std::vector<std::string> pa{"--domain",          domain,    "--summary",       dir + "/summary.json",
                              "--peers",           "pd_peer", "--state-readers", "pd_peer",
                              "--command-writers", "pd_peer", "--log-level",     "warn"};
  pa.insert(pa.end(), plant_args.begin(), plant_args.end());
  std::vector<std::string> ca{"--domain", domain, "--command-readers", "plant"};
  ca.insert(ca.end(), peer_args.begin(), peer_args.end());
  ChildProcess plant("bin/plant_node", pa, dir + "/plant.out");
  ChildProcess peer("bin/ntvarm_pd_peer", ca, dir + "/peer.out");
  EXPECT_EQ(plant.wait_for(kRunTimeout), 0) << "plant_node failed, see " << dir;
  peer.kill(SIGTERM);
  peer.wait_for(std::chrono::seconds(5));
  return json::parse(testing::read_file(dir + "/summary.json"));
}

TEST(PlantNode, PdGravityHoldsSetPoint) {
  // Closed loop M e'' + kd e' + kp e = 0 (exact gravity compensation, the Coriolis term vanishes at rest):
  // kp = 400, kd = 80 give a slowest decay rate of min(kd / 2 M11, kp / kd) ~ 4.4 1/s (M11 <= 9.1 kg m^2), so
  // after 3 s the initial 0.5 rad error is below 0.5 e^-13 ~ 1e-6 rad; 1e-4 leaves room for the first-order
  // integrator, nothing else.
  const json s = run_plant_with_peer({"--duration", "3", "--q0", "0.2,-0.3"},
                                     {"--setpoint", "0.7,0.4", "--kp", "400", "--kd", "80"}, "setpoint");
  EXPECT_EQ(s["steps"], 3000);
  EXPECT_EQ(s["commands_applied"], 3000);
  EXPECT_EQ(s["missed_periods"], 0);
  EXPECT_NEAR(s["final_q"][0].get<double>(), 0.7, 1e-4);
  EXPECT_NEAR(s["final_q"][1].get<double>(), 0.4, 1e-4);
  EXPECT_NEAR(s["final_qd"][0].get<double>(), 0.0, 1e-3);
}

// Hash of every joint state seen on the bus, bit for bit. Its participant announces the node name
// "state_recorder", so a plant can name it among its state readers and wait for it by identity.
class StateRecorder {
 public:
  explicit StateRecorder(std::uint32_t domain)
      : participant_(tp::Domain(domain, tp::loopback_config()), named("state_recorder")),
        topic_(participant_),
        reader_(participant_, topic_, tp::QosProfile::keep_all()) {}
  void drain() {
    reader_.take_each([&](const msg::JointState& s, const tp::SampleInfo&) {
      // The plant writes state 0 again, unchanged, until a controller answers it (its start handshake); the
      // stream is the sequence of distinct steps.
      if (count_ > 0 && s.step == last_step_) return;
      last_step_ = s.step;
      mix(s.step);
      for (double v : tp::view(s.q)) mix(bits(v));
      for (double v : tp::view(s.qd)) mix(bits(v));
      ++count_;
    });
  }
  std::uint64_t hash() const { return hash_; }
  std::uint64_t count() const { return count_; }

 private:
  static tp::ParticipantSettings named(const std::string& name) {
    tp::ParticipantSettings settings;
    settings.node_name = name;
    return settings;
  }
  static std::uint64_t bits(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  void mix(std::uint64_t v) { hash_ = (hash_ ^ v) * 1099511628211ULL; }
  tp::Participant participant_;
  tp::Topic<msg::JointState> topic_;
  tp::Reader<msg::JointState> reader_;
  std::uint64_t hash_ = 1469598103934665603ULL, count_ = 0, last_step_ = 0;
};

std::pair<std::uint64_t, std::uint64_t> recorded_run(const std::string& name, const std::string& seed) {
  const std::string dir = testing::scratch_dir(name);
  const std::uint32_t domain = tp::test_domain_id();
  StateRecorder recorder(domain);
  ChildProcess plant(
      "bin/plant_node",
      {"--domain", std::to_string(domain), "--duration", "1", "--q0", "0.1,0.2", "--noise-type", "uniform",
       "--noise-q", "0.01", "--noise-qd", "0.01", "--seed", seed, "--summary", dir + "/summary.json",
       // Repeatability is the property here, not the timeout: on a loaded machine a process can stall
       // longer than the default 0.2 s.
       "--lockstep-timeout", "5",
       // Step 0 waits until the state writer matched the recorder's reader too, so state 0 reaches it.
       "--peers", "pd_peer", "--state-readers", "pd_peer,state_recorder", "--command-writers", "pd_peer",
       "--log-level", "warn"},
      dir + "/plant.out");
  ChildProcess peer("bin/ntvarm_pd_peer",
                    {"--domain", std::to_string(domain), "--setpoint", "1,1", "--command-readers", "plant"},
                    dir + "/peer.out");
  const auto end = std::chrono::steady_clock::now() + kRunTimeout;
  while (plant.running() && std::chrono::steady_clock::now() < end) {
    recorder.drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(plant.wait_for(std::chrono::seconds(1)), 0);
  // A clean exit, so the next run on this domain does not discover this peer's endpoints as stale ones.
  peer.kill(SIGTERM);
  peer.wait_for(std::chrono::seconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  recorder.drain();
  // Repeatability holds for runs in which every step was answered in time; a timed-out step (the controller
  // missed a state, or stalled past the lockstep timeout) is a different run, reported as such.
  const json summary = json::parse(testing::read_file(dir + "/summary.json"));
  EXPECT_EQ(summary["missed_periods"], 0) << name << ": " << summary.dump();
  EXPECT_EQ(summary["late_commands"], 0) << name;
  return {recorder.hash(), recorder.count()};
}

TEST(PlantNode, LockstepRunsAreBitForBitRepeatable) {
  const auto a = recorded_run("repeat_a", "7");
  const auto b = recorded_run("repeat_b", "7");
  const auto c = recorded_run("repeat_c", "8");
  EXPECT_EQ(a.second, 1001u);  // states 0..1000
  EXPECT_EQ(a.second, b.second);
  EXPECT_EQ(a.first, b.first) << "same seed, same streams";
  EXPECT_NE(a.first, c.first) << "another noise seed must change the stream";
}

TEST(PlantNode, BadCommandsAreRejectedAndTheNodeCarriesOn) {
  for (const std::string bad : {"nan", "size", "huge", "step", "source"}) {
    SCOPED_TRACE(bad);
    std::vector<std::string> plant_args{"--duration", "0.5", "--q0", "0.5,0.5"};
    if (bad == "source") plant_args.insert(plant_args.end(), {"--source", "pd_peer"});
    const json s = run_plant_with_peer(plant_args, {"--setpoint", "0.5,0.5", "--bad", bad}, "bad_" + bad);
    EXPECT_EQ(s["steps"], 500);
    // A refused command of the selected source for the current step ends that step's wait at once (fail
    // fast): the step is a missed period, and the good command sent after it arrives late. Commands of
    // another source or for another step do not answer the step, so the good one is applied every time.
    const bool answers_the_step = bad == "nan" || bad == "size" || bad == "huge";
    if (answers_the_step) {
      EXPECT_EQ(s["commands_applied"].get<int>() + s["missed_periods"].get<int>(), 500)
          << "each step applied its good command or was ended by the refusal";
    } else {
      EXPECT_EQ(s["commands_applied"], 500) << "every good command applied";
      EXPECT_EQ(s["hold_engagements"], 0);
    }
    const json& r = s["rejected"];
    const std::uint64_t rejected = r["bad_size"].get<std::uint64_t>() + r["not_finite"].get<std::uint64_t>() +
                                   r["out_of_limits"].get<std::uint64_t>() +
                                   r["wrong_source"].get<std::uint64_t>() +
                                   r["wrong_step"].get<std::uint64_t>();
    EXPECT_EQ(rejected, 500u) << "every bad command rejected";
    EXPECT_NEAR(s["final_q"][0].get<double>(), 0.5, 1e-6) << "the arm held its set point throughout";
  }
}

TEST(PlantNode, RealtimeModeIsPacedByTheWallClockAndAppliesCommands) {
  const json s = run_plant_with_peer({"--mode", "realtime", "--duration", "0.5", "--q0", "0.2,-0.3"},
                                     {"--setpoint", "0.2,-0.3"}, "realtime");
  constexpr double kPeriod = 0.001;
  const auto steps = s["steps"].get<std::uint64_t>();
  EXPECT_EQ(steps, 500u);
  // Paced by absolute slots: each step waits for its slot (after a stall the schedule moves later, never
  // earlier), so the run is never shorter than 500 periods; it is longer only by the listed slips (each
  // deadline miss moves the schedule by its window, to - from) plus the last step's work and the final write
  // (one period each, unless late, which would be a listed miss).
  const double wall = s["wall_time_s"].get<double>();
  EXPECT_GE(wall, steps * kPeriod - 1e-6);
  ASSERT_LE(s["deadline_misses"].get<std::size_t>(), s["deadline_miss_windows"].size()) << "all listed";
  double slips = 0.0;
  for (const json& w : s["deadline_miss_windows"])
    slips += static_cast<double>(w[2].get<std::int64_t>() - w[1].get<std::int64_t>()) * 1e-9;
  EXPECT_LE(wall, steps * kPeriod + slips + 2 * kPeriod) << s.dump(1);
  // A state's lateness after its slot is the wake-up plus one step's work (~0.1 ms here at SCHED_FIFO), so
  // its median stays under a quarter period. A schedule that drifts (each period slept relative to the last
  // wake-up) grows the lateness by that work every period until it passes a period and restarts: lateness
  // spread evenly over [0, period], median half a period.
  EXPECT_LT(s["state_lateness_p50_us"].get<double>(), 0.25 * kPeriod * 1e6) << s.dump(1);
  // A period without a command is a missed period; the peer's answer (a round trip, ~0.1 ms here) arrives
  // within its period in most.
  EXPECT_LT(s["deadline_misses"].get<std::uint64_t>(), steps / 2) << s.dump(1);
  EXPECT_LT(s["latency_p50_us"].get<double>(), kPeriod * 1e6) << s.dump(1);
  EXPECT_LE(s["latency_p50_us"].get<double>(), s["latency_p99_us"].get<double>());
  EXPECT_LT(s["missed_periods"].get<std::uint64_t>(), steps / 2) << s.dump(1);
  EXPECT_GE(s["commands_applied"].get<std::uint64_t>() + s["missed_periods"].get<std::uint64_t>(), steps);
  // PD + gravity at its own set point, from rest there, commands G(q0) every step, and a period without a
  // command holds the last one (zero-order hold; before the first, the plant's hold torque, also G(q0)):
  // the arm stays at q0 up to the rounding of 500 Bullet steps. Any other torque in any period (a dropped
  // hold, a stale or foreign command) moves it by ~g dt^2 ~ 1e-5 rad per period and takes seconds to decay.
  EXPECT_NEAR(s["final_q"][0].get<double>(), 0.2, 1e-9) << s.dump(1);
  EXPECT_NEAR(s["final_q"][1].get<double>(), -0.3, 1e-9) << s.dump(1);
  EXPECT_NEAR(s["final_qd"][0].get<double>(), 0.0, 1e-9) << s.dump(1);
  EXPECT_NEAR(s["final_qd"][1].get<double>(), 0.0, 1e-9) << s.dump(1);
  // The default priority where the machine grants it; where it does not, the pacing above still holds.
  if (testing::fifo_refused(70).empty()) {
    EXPECT_EQ(s["fifo_priority"], 70);
  }
}

TEST(PlantNode, SafeHoldEngagesAfterControllerLossAndReleasesOnReturn) {
  const std::string dir = testing::scratch_dir("hold");
  const std::string domain = domain_arg();
  const int hold_after = 5;
  ChildProcess plant("bin/plant_node",
                     {"--domain",
                      domain,
                      "--duration",
                      "1.5",
                      "--q0",
                      "0.4,0.3",
                      "--hold-after",
                      std::to_string(hold_after),
                      "--lockstep-timeout",
                      "0.3",
                      "--peers",
                      "first,second",
                      "--state-readers",
                      "first,second",
                      "--command-writers",
                      "first,second",
                      "--summary",
                      dir + "/summary.json",
                      "--log-level",
                      "warn"},
                     dir + "/plant.out");
  // The first controller answers steps 0..499 and dies by SIGKILL; the second one answers from step 520 on,
  // so the plant runs 20 periods without a valid command in between. It waits for step 500's command until
  // discovery drops the first's participant (its lease, 10 s: it is gone by identity); then, with no source
  // configured and the second alive (it must not leave while the plant waits: --idle-exit), each step
  // without a command is a missed period after one lockstep timeout, as the second may answer it. The
  // lockstep timeout (one such period
  // in wall time) is 0.3 s so that a peer time-shared on a loaded machine does not miss step 499 or 520 as
  // well (at 0.1 s one run in nine here had step 499's command arrive after it, with the CPUs busy). The
  // plant waits for both by name (a count of matched endpoints would let state 0 go out before a peer's
  // reader knew the plant's writer, and the peer would answer it twice).
  ChildProcess first("bin/ntvarm_pd_peer",
                     {"--domain", domain, "--source", "first", "--setpoint", "0.4,0.3", "--exit-after", "500",
                      "--crash", "--command-readers", "plant"},
                     dir + "/first.out");
  ChildProcess second("bin/ntvarm_pd_peer",
                      {"--domain", domain, "--source", "second", "--setpoint", "0.4,0.3", "--start-at", "520",
                       "--command-readers", "plant", "--idle-exit", "60"},
                      dir + "/second.out");
  ASSERT_EQ(plant.wait_for(kRunTimeout), 0);
  second.kill(SIGTERM);
  const json s = json::parse(testing::read_file(dir + "/summary.json"));
  ASSERT_GE(s["hold_episodes"].size(), 1u) << s.dump();
  const json& e = s["hold_episodes"][0];
  EXPECT_EQ(e["engaged_step"].get<std::uint64_t>() - e["last_commanded_step"].get<std::uint64_t>(),
            static_cast<std::uint64_t>(hold_after))
      << "engaged exactly after the configured number of periods";
  EXPECT_EQ(e["last_commanded_step"].get<std::uint64_t>(), 499u);
  EXPECT_EQ(e["released_step"].get<std::uint64_t>(), 520u) << "released when a controller returned";
  EXPECT_EQ(first.wait_for(std::chrono::seconds(5)), 128 + SIGKILL);
  EXPECT_EQ(s["steps"], 1500);
  // Gravity compensation + damping kept the arm near where it was; the second controller brought it back.
  EXPECT_NEAR(s["final_q"][0].get<double>(), 0.4, 1e-2);
  EXPECT_NEAR(s["final_q"][1].get<double>(), 0.3, 1e-2);
}

TEST(PlantNode, RefusesToStartWithoutItsLoopPeersNamed) {
  const std::string dir = testing::scratch_dir("no_peers");
  const std::string domain = domain_arg();
  // Through a shell, for its log (stderr) in the output file.
  ChildProcess none("/bin/sh", {"-c", "exec bin/plant_node --domain " + domain + " --duration 1 2>&1"},
                    dir + "/none.out");
  ASSERT_EQ(none.wait_for(std::chrono::seconds(30)), 2) << "a plant without peers must be refused";
  const std::string out = testing::read_file(dir + "/none.out");
  for (const char* named :
       {"--peers (peers)", "--state-readers (state_readers)", "--command-writers (command_writers)"})
    EXPECT_NE(out.find(named), std::string::npos) << named << ": " << out;
  // Only the missing ones are named.
  ChildProcess some("/bin/sh",
                    {"-c", "exec bin/plant_node --domain " + domain + " --duration 1 --peers ctrl 2>&1"},
                    dir + "/some.out");
  ASSERT_EQ(some.wait_for(std::chrono::seconds(30)), 2);
  const std::string partly = testing::read_file(dir + "/some.out");
  EXPECT_EQ(partly.find("--peers (peers)"), std::string::npos) << partly;
  EXPECT_NE(partly.find("--state-readers (state_readers)"), std::string::npos) << partly;
}

// An observer on the bus as a recorder (or a tool) is: announced and READY, reading the states and holding a
// command writer. It matches the plant's state writer and command reader, but it is not the peer the plant
// named: no state goes out until the named controller is there, and then the run is the controller's.
TEST(PlantNode, NamedPeersAreWaitedForWhileOnlyAnObserverMatched) {
  const std::string dir = testing::scratch_dir("observer_only");
  const std::uint32_t domain = tp::test_domain_id();
  tp::ParticipantSettings as_recorder;
  as_recorder.node_name = "recorder";
  tp::Participant observer(tp::Domain(domain, tp::loopback_config()), as_recorder);
  tp::Topic<msg::JointState> state_topic(observer);
  tp::Topic<msg::JointCommand> command_topic(observer);
  tp::Topic<msg::NodeStatus> node_topic(observer);
  tp::Reader<msg::JointState> states(observer, state_topic, tp::QosProfile::keep_all());
  tp::Writer<msg::JointCommand> commands(observer, command_topic, tp::QosProfile::keep_all());
  NodeStatusWriter status(observer, node_topic, "recorder", "recorder");
  std::uint64_t failures = 0;
  status.publish(ntvarm_msg_NODE_READY, 0, "recording", failures);

  ChildProcess plant("bin/plant_node",
                     {"--domain", std::to_string(domain), "--duration", "0.5", "--q0", "0.5,0.5", "--peers",
                      "pd_peer,recorder", "--state-readers", "pd_peer,recorder", "--command-writers",
                      "pd_peer", "--summary", dir + "/summary.json", "--log-level", "warn"},
                     dir + "/plant.out");
  // The observer's endpoints match the plant's within well under a second on loopback (discovery is tens of
  // milliseconds here); 3 s of silence is not a slow start.
  const auto quiet_until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  std::size_t seen = 0;
  while (std::chrono::steady_clock::now() < quiet_until) {
    seen += states.take_each([](const msg::JointState&, const tp::SampleInfo&) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GT(states.matched_writers(), 0) << "the observer matched the plant's state writer";
  EXPECT_GT(commands.matched_readers(), 0) << "the plant's command reader matched the observer's writer";
  EXPECT_EQ(seen, 0u) << "the plant started on an observer's match";
  ASSERT_TRUE(plant.running());

  ChildProcess peer(
      "bin/ntvarm_pd_peer",
      {"--domain", std::to_string(domain), "--setpoint", "0.5,0.5", "--command-readers", "plant"},
      dir + "/peer.out");
  ASSERT_EQ(plant.wait_for(kRunTimeout), 0);
  peer.kill(SIGTERM);
  peer.wait_for(std::chrono::seconds(5));
  const json s = json::parse(testing::read_file(dir + "/summary.json"));
  EXPECT_EQ(s["steps"], 500);
  EXPECT_EQ(s["commands_applied"], 500) << "every step answered by the named controller";
  EXPECT_EQ(s["hold_engagements"], 0);
}

}  // namespace
}  // namespace ntvarm
