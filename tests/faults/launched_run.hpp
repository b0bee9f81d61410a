#pragma once
// `ntv launch` of a scenario given as text, in its own run folder and DDS domain, for the fault tests.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace ntvarm::testing {

namespace fs = std::filesystem;
using nlohmann::json;

inline std::string domain(int offset) { return std::to_string(ntvarm::transport::test_domain_id(offset)); }

inline json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in, nullptr, false);
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

struct Launched {
  std::string dir;
  int exit = -1;
  json summary;
};

// fifo_priority > 0: the launcher and so every node it starts run at SCHED_FIFO (chrt), for a lockstep run
// timed apart from the machine's time-shared load (scenario `scheduling` is for realtime runs only).
inline Launched launch(const std::string& name, const std::string& scenario_text, int domain_offset,
                       const std::vector<std::string>& extra_args = {}, int fifo_priority = 0) {
  Launched l;
  l.dir = "test_scratch/faults_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(l.dir);
  fs::create_directories(l.dir + "_in");
  const std::string scenario = l.dir + "_in/" + name + ".yaml";
  std::ofstream(scenario) << scenario_text;
  std::vector<std::string> args = {
      "launch", scenario, "--run-dir", l.dir, "--domain", domain(domain_offset), "--no-plot", "--quiet"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  if (fifo_priority > 0) args.insert(args.begin(), {"-f", std::to_string(fifo_priority), "bin/ntv"});
  ChildProcess p(fifo_priority > 0 ? "/usr/bin/chrt" : "bin/ntv", args, l.dir + "_in/launch.out");
  l.exit = p.wait_for(std::chrono::seconds(150));
  l.summary = read_json(l.dir + "/summary.json");
  return l;
}

// Whether this process may start others at SCHED_FIFO `priority` (a container may refuse it).
inline bool fifo_allowed(int priority) {
  ChildProcess p("/usr/bin/chrt", {"-f", std::to_string(priority), "/bin/true"}, "/dev/null");
  return p.wait_for(std::chrono::seconds(10)) == 0;
}

}  // namespace ntvarm::testing
