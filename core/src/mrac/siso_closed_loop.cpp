#include "ntvarm/mrac/siso_closed_loop.hpp"

#include <stdexcept>

namespace ntvarm::mrac {

void validate(const SimulationOptions& options) {
  if (!(std::isfinite(options.duration) && options.duration > 0.0)) {
    throw std::invalid_argument("SimulationOptions.duration must be finite and > 0");
  }
  if (!(std::isfinite(options.step) && options.step > 0.0 && options.step <= options.duration)) {
    throw std::invalid_argument("SimulationOptions.step must be finite, > 0 and <= duration");
  }
  if (options.record_every < 1) throw std::invalid_argument("SimulationOptions.record_every must be >= 1");
  if (!(options.divergence_limit > 0.0)) {
    throw std::invalid_argument("SimulationOptions.divergence_limit must be > 0");
  }
}

void validate(const SisoPlant& plant) {
  if (!plant.output || !plant.derivative) {
    throw std::invalid_argument("SisoPlant '" + plant.name + "': output and derivative must be set");
  }
  if (plant.initial_state.size() == 0 || !plant.initial_state.allFinite()) {
    throw std::invalid_argument("SisoPlant '" + plant.name + "': initial_state must be non-empty and finite");
  }
}

void validate(const FirstOrderReferenceModel& model) {
  if (!model.reference) throw std::invalid_argument("FirstOrderReferenceModel.reference must be set");
  if (!(std::isfinite(model.a_m) && model.a_m > 0.0)) {
    throw std::invalid_argument("FirstOrderReferenceModel.a_m must be finite and > 0 (a stable model)");
  }
  if (!std::isfinite(model.b_m) || !std::isfinite(model.initial_output)) {
    throw std::invalid_argument("FirstOrderReferenceModel.b_m and initial_output must be finite");
  }
}

}  // namespace ntvarm::mrac
