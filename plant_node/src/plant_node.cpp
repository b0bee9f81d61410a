#include "ntvarm/plant/plant_node.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "ntvarm/node/observers.hpp"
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

void check_loop_peers(const PlantOptions& o) {
  std::string missing;
  const auto need = [&](const std::vector<std::string>& names, const char* flag, const char* field) {
    if (names.empty()) missing += (missing.empty() ? "" : ", ") + std::string(flag) + " (" + field + ")";
  };
  need(o.peers, "--peers", "peers");
  need(o.state_readers, "--state-readers", "state_readers");
  need(o.command_writers, "--command-writers", "command_writers");
  if (missing.empty()) return;
  throw std::invalid_argument(
      o.node_name + ": name the loop's peers by node name: " + missing +
      " not given (for example --peers controller --state-readers controller --command-writers controller, "
      "as ntv launch names them in plant.yaml). Step 0 waits for those nodes by identity; a count of matched "
      "endpoints would let an observer, a recorder say, stand for the controller");
}

PlantSummary run_plant(const PlantOptions& options) {
  check_loop_peers(options);
  node::parse_observers(options.observers);  // a malformed one fails here, before anything is on the bus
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
