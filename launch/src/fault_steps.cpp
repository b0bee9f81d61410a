#include "ntvarm/launch/fault_steps.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ntvarm::launch {

std::uint64_t fault_step(double t, double dt, std::uint64_t steps) {
  if (steps == 0) return 0;
  const double k = std::ceil(t / dt - 1e-9);
  if (!(k > 0.0)) return 0;
  return std::min(static_cast<std::uint64_t>(k), steps - 1);
}

bool restarted(const Scenario& s, const std::string& node) {
  const auto& r = s.supervise.restart;
  return std::find(r.begin(), r.end(), node) != r.end();
}

std::uint64_t restart_step(const Scenario& s, const FaultSpec& f) {
  return fault_step(f.at + f.down, s.dt, s.steps());
}

std::vector<plant::StepPause> lockstep_pauses(const Scenario& s) {
  std::map<std::uint64_t, std::vector<std::string>> rejoin;
  for (const FaultSpec& f : s.faults) {
    rejoin[fault_step(f.at, s.dt, s.steps())];
    if (restarted(s, f.node)) {
      std::vector<std::string>& names = rejoin[restart_step(s, f)];
      if (std::find(names.begin(), names.end(), f.node) == names.end()) names.push_back(f.node);
    }
  }
  std::vector<plant::StepPause> out;
  for (auto& [step, names] : rejoin) out.push_back({step, names});
  return out;
}

}  // namespace ntvarm::launch
