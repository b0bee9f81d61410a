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

inline Launched launch(const std::string& name, const std::string& scenario_text, int domain_offset,
                       const std::vector<std::string>& extra_args = {}) {
  Launched l;
  l.dir = "test_scratch/faults_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(l.dir);
  fs::create_directories(l.dir + "_in");
  const std::string scenario = l.dir + "_in/" + name + ".yaml";
  std::ofstream(scenario) << scenario_text;
  std::vector<std::string> args = {
      "launch", scenario, "--run-dir", l.dir, "--domain", domain(domain_offset), "--no-plot", "--quiet"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  ChildProcess p("bin/ntv", args, l.dir + "_in/launch.out");
  l.exit = p.wait_for(std::chrono::seconds(150));
  l.summary = read_json(l.dir + "/summary.json");
  return l;
}

}  // namespace ntvarm::testing
