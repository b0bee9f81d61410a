#include "ntvarm/plant/plant_node.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/plant/plant.hpp"

namespace ntvarm::plant {

ClockMode parse_clock_mode(const std::string& name) {
  if (name == "lockstep") return ClockMode::lockstep;
  if (name == "realtime") return ClockMode::realtime;
  throw std::invalid_argument("unknown plant mode '" + name + "' (lockstep, realtime)");
}

PlantSummary run_plant(const PlantOptions& options) {
  RealtimeGrant grant;
  if (options.mode == ClockMode::realtime) {
    // Before the participant exists, so DDS's receive threads inherit the scheduling class.
    grant = enter_realtime(options.realtime_priority, options.lock_memory, options.realtime_cpu);
    if (!grant.refused.empty()) {
      spdlog::info("{}: running without {}", options.node_name, grant.refused);
    }
  }
  Plant plant(options, grant);
  const StopFlag& stop = StopFlag::process();
  PlantSummary summary = plant.run(stop);
  if (!options.summary_path.empty()) write_summary_file(options.summary_path, summary.to_json());
  return summary;
}

}  // namespace ntvarm::plant
