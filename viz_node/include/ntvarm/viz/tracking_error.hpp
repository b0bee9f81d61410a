// The tracking error e = q_d - q per step, for a plot: Foxglove's plots cannot subtract one topic from
// another. The measured q (JointState) and q_d (Reference, or the controller's trajectory) of a step arrive
// separately and in either order (the controller publishes the reference of step k when it answers state
// k); a step's error is made once both are in. What waits for its partner is bounded, oldest forgotten first.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace ntvarm::viz {

struct JointsAtStep {
  std::uint64_t step = 0;
  double sim_time = 0.0;
  Eigen::VectorXd q;
};

struct TrackingErrorSample {
  std::uint64_t step = 0;
  double sim_time = 0.0;  // the state's
  Eigen::VectorXd q, q_d, e;
};

class TrackingError {
 public:
  explicit TrackingError(std::size_t max_waiting = 4096) : max_waiting_(max_waiting) {}

  // The error of the step once both of its halves are in; empty while one is missing, and for a pair whose
  // sizes differ or whose error is not finite (nothing to plot). Unpaired entries of earlier steps are
  // dropped when a step pairs: they would never pair in order.
  std::optional<TrackingErrorSample> add_state(JointsAtStep state) { return add(std::move(state), false); }
  std::optional<TrackingErrorSample> add_reference(JointsAtStep reference) {
    return add(std::move(reference), true);
  }

  std::size_t waiting() const { return states_.size() + references_.size(); }

 private:
  std::optional<TrackingErrorSample> add(JointsAtStep joints, bool is_reference);

  std::size_t max_waiting_;
  std::map<std::uint64_t, JointsAtStep> states_, references_;  // by step, waiting for their partner
};

// The message (JSON: step, sim_time, q, q_d, e) and its JSON schema.
std::string tracking_error_json(const TrackingErrorSample& sample);
std::string tracking_error_schema();

}  // namespace ntvarm::viz
