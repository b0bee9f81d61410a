// Closed-loop rate of the distributed simulation against raw Cyclone DDS ping-pong, measured in one run:
//   build/bin/bench_loop [--steps N] [--realtime-seconds S] [--full]
// prints JSON: loop_steps_per_s (lockstep plant_node + a trivial controller process), pingpong_roundtrips_per_s
// (two processes exchanging a JointState and a JointCommand of the same size, reliable, keep-all), ratio, and
// for the realtime mode at 1 kHz: deadline_misses, latency_p50_us, latency_p99_us (state published -> command
// received by the plant).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "../tests/support/child_process.hpp"
#include "ntvarm/transport/transport.hpp"

namespace tp = ntvarm::transport;
using nlohmann::json;

namespace {

std::string bin_dir(const char* argv0) { return std::filesystem::path(argv0).parent_path().string(); }

json run_loop(const std::string& bin, unsigned domain, const std::string& mode, double duration,
              const std::string& dir) {
  const std::string summary = dir + "/plant_" + mode + ".json";
  ntvarm::testing::ChildProcess plant(
      bin + "/plant_node", {"--domain", std::to_string(domain), "--mode", mode, "--duration", std::to_string(duration),
                            "--status-every", "0", "--summary", summary, "--log-level", "warn"},
      dir + "/plant_" + mode + ".out");
  ntvarm::testing::ChildProcess peer(bin + "/ntvarm_pd_peer",
                                     {"--domain", std::to_string(domain), mode == "lockstep" ? "--trivial" : "--kp=0"},
                                     dir + "/peer_" + mode + ".out");
  if (plant.wait_for(std::chrono::seconds(static_cast<int>(duration * 10 + 120))) != 0) {
    throw std::runtime_error("plant_node failed in " + mode + " mode; see " + dir);
  }
  peer.kill(SIGTERM);
  peer.wait_for(std::chrono::seconds(5));
  return json::parse(ntvarm::testing::read_file(summary));
}

int pong(unsigned domain, std::uint64_t count) {
  tp::Participant p(domain, tp::loopback_config());
  tp::Topic<ntvarm::msg::JointState> ping_topic(p, "bench/ping");
  tp::Topic<ntvarm::msg::JointCommand> pong_topic(p, "bench/pong");
  tp::Reader<ntvarm::msg::JointState> in(p, ping_topic, tp::QosProfile::keep_all());
  tp::Writer<ntvarm::msg::JointCommand> out(p, pong_topic, tp::QosProfile::keep_all());
  tp::WaitSet ws(p);
  ws.attach(in, 1);
  tp::Sample<ntvarm::msg::JointCommand> reply;
  tp::assign_joints(reply->tau, Eigen::VectorXd::Zero(2), "tau");
  std::uint64_t answered = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (answered < count && std::chrono::steady_clock::now() < give_up) {
    ws.wait(std::chrono::milliseconds(100));
    in.take_each([&](const ntvarm::msg::JointState& s, const tp::SampleInfo&) {
      reply->step = s.step;
      out.write(reply);
      ++answered;
    });
  }
  out.wait_for_acknowledgments(std::chrono::seconds(2));
  return 0;
}

double ping(unsigned domain, std::uint64_t count) {
  tp::Participant p(domain, tp::loopback_config());
  tp::Topic<ntvarm::msg::JointState> ping_topic(p, "bench/ping");
  tp::Topic<ntvarm::msg::JointCommand> pong_topic(p, "bench/pong");
  tp::Writer<ntvarm::msg::JointState> out(p, ping_topic, tp::QosProfile::keep_all());
  tp::Reader<ntvarm::msg::JointCommand> in(p, pong_topic, tp::QosProfile::keep_all());
  tp::WaitSet ws(p);
  ws.attach(in, 1);
  if (!out.wait_for_readers(1, std::chrono::seconds(30)) || !in.wait_for_writers(1, std::chrono::seconds(30))) {
    throw std::runtime_error("ping-pong peers did not discover each other");
  }
  // Same payload as the loop's JointState: two joints, four vectors.
  tp::Sample<ntvarm::msg::JointState> s;
  for (auto* seq : {&s->q, &s->qd, &s->q_true, &s->qd_true}) tp::assign_joints(*seq, Eigen::VectorXd::Zero(2), "v");
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < count; ++k) {
    s->step = k;
    out.write(s);
    bool got = false;
    while (!got) {
      ws.wait(std::chrono::seconds(5));
      got = in.take_each([](const ntvarm::msg::JointCommand&, const tp::SampleInfo&) {}) > 0;
    }
  }
  return static_cast<double>(count) / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_loop: closed-loop steps/s vs raw DDS ping-pong, and realtime deadline/latency figures"};
  std::uint64_t steps = 20000;
  double realtime_seconds = 60.0;
  bool skip_realtime = false, full = false;
  app.add_option("--steps", steps, "lockstep steps (and ping-pong round trips)")->capture_default_str();
  app.add_option("--realtime-seconds", realtime_seconds, "realtime run length at 1 kHz")->capture_default_str();
  app.add_flag("--skip-realtime", skip_realtime, "only the lockstep and ping-pong figures");
  app.add_flag("--full", full, "the full node set (needs the estimator, recorder and wire nodes; not yet built)");
  CLI11_PARSE(app, argc, argv);
  if (full) {
    std::fprintf(stderr, "bench_loop: --full needs the estimator, recorder and wire nodes, which are not built yet\n");
    return 3;
  }
  const std::string bin = bin_dir(argv[0]);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/bench_loop_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const unsigned domain = static_cast<unsigned>(tp::test_domain_id());

  // Ping-pong first, in a forked child that creates its DDS entities after the fork.
  const pid_t child = fork();
  if (child == 0) _exit(pong(domain, steps));
  const double pingpong = ping(domain, steps);
  int status = 0;
  waitpid(child, &status, 0);

  const json lockstep = run_loop(bin, domain, "lockstep", static_cast<double>(steps) * 1e-3, dir);
  const double loop_rate = lockstep["steps"].get<double>() / lockstep["wall_time_s"].get<double>();
  json out{{"loop_steps_per_s", loop_rate},
           {"pingpong_roundtrips_per_s", pingpong},
           {"ratio", loop_rate / pingpong},
           {"lockstep_steps", lockstep["steps"]}};
  if (!skip_realtime) {
    const json rt = run_loop(bin, domain, "realtime", realtime_seconds, dir);
    out["realtime_seconds"] = realtime_seconds;
    out["deadline_misses"] = rt["deadline_misses"];
    out["missed_periods"] = rt["missed_periods"];
    out["latency_p50_us"] = rt["latency_p50_us"];
    out["latency_p99_us"] = rt["latency_p99_us"];
    out["latency_max_us"] = rt["latency_max_us"];
    out["realtime_steps"] = rt["steps"];
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
