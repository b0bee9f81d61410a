// The point runner: one point of a sweep in this process (sweep_run.hpp), and the sweep.json it reads.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/launcher.hpp"
#include "ntvarm/launch/scenario.hpp"
#include "ntvarm/launch/scenario_overrides.hpp"
#include "ntvarm/launch/sweep_run.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "sweep_support.hpp"

namespace ntvarm::launch {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace sweep_detail;

void write_sweep_description(const Sweep& sweep, const std::string& output_dir) {
  fs::create_directories(fs::path(output_dir) / "points");
  json d = sweep_description(sweep);
  d["digest"] = scenario_digest(sweep.scenario);
  const std::string path = (fs::path(output_dir) / "sweep.json").string();
  {
    std::ofstream out(path + ".tmp");
    out << d.dump(1) << "\n";
  }
  fs::rename(path + ".tmp", path);
}

int run_point(const std::string& output_dir, std::size_t id, const std::string& bin_dir,
              const std::function<bool()>& stop_requested) {
  const json d = read_json_file((fs::path(output_dir) / "sweep.json").string());
  if (!d.is_object() || !d.contains("points") || id >= d["points"].size()) {
    std::cerr << "ntv sweep: " << output_dir << "/sweep.json has no point " << id << "\n";
    return 2;
  }
  const std::string scenario_path = d["scenario"].get<std::string>();
  PointRecord r;
  r.id = id;
  r.overrides = d["points"][id]["overrides"].get<std::vector<std::string>>();
  r.digest = d["digest"].get<std::string>();
  const std::string dir = point_dir(output_dir, id);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream log(dir + "/point.log");
  const auto started = Clock::now();

  Scenario scenario;
  try {
    YAML::Node doc = load_yaml_file(scenario_path);
    apply_overrides(doc, r.overrides);
    scenario = parse_scenario(doc, scenario_path, fs::path(scenario_path).parent_path().string());
  } catch (const std::exception& e) {
    r.status = "refused";
    r.error = e.what();
    log << "scenario refused: " << r.error << "\n";
    write_record(dir, r);
    return 0;
  }
  LaunchOptions lo;
  lo.bin_dir = bin_dir;
  lo.run_dir = dir + "/run";
  // Its own domain whatever the scenario says: concurrent points must never meet on the bus.
  lo.domain = static_cast<std::uint32_t>(transport::test_domain_id());
  lo.progress = false;
  lo.print = [&log](const std::string& line) { log << line << std::endl; };
  lo.stop_requested = stop_requested;
  try {
    const LaunchResult result = launch(scenario, lo);
    if (stop_requested && stop_requested()) {
      log << "stopped: no result\n";
      return 1;
    }
    const json summary = read_json_file(result.summary_path);
    const bool success = summary.is_object() && summary.value("success", false);
    r.status = success ? "ok" : "failed";
    if (!success) {
      r.error = summary.is_object() && summary.contains("failure") && summary["failure"].is_string()
                    ? summary["failure"].get<std::string>()
                    : result.failure;
      if (r.error.empty()) r.error = summary.is_object() ? "the run says success: false" : "no summary.json";
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.error = e.what();
  }
  r.wall_time_s = seconds_since(started);
  log << "point " << id << ": " << r.status << (r.error.empty() ? "" : ": " + r.error) << "\n";
  write_record(dir, r);
  return 0;
}

}  // namespace ntvarm::launch
