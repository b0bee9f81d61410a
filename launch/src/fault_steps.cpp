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
  std::map<std::uint64_t, plant::StepPause> pauses;
  const auto add = [](std::vector<std::string>& names, const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  for (const FaultSpec& f : s.faults) {
    const std::uint64_t step = fault_step(f.at, s.dt, s.steps());
    add(pauses[step].stops, f.node);
    if (restarted(s, f.node)) add(pauses[restart_step(s, f)].rejoin, f.node);
  }
  std::vector<plant::StepPause> out;
  for (auto& [step, pause] : pauses) {
    pause.step = step;
    out.push_back(pause);
  }
  return out;
}

}  // namespace ntvarm::launch
