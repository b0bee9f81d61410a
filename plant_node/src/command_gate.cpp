#include "ntvarm/plant/command_gate.hpp"

#include <stdexcept>

namespace ntvarm::plant {

std::string_view describe(Verdict verdict) {
  switch (verdict) {
    case Verdict::accepted:
      return "accepted";
    case Verdict::bad_size:
      return "wrong number of joints";
    case Verdict::not_finite:
      return "non-finite torque";
    case Verdict::out_of_limits:
      return "torque far beyond the joint limit";
    case Verdict::wrong_source:
      return "not from the selected source";
    case Verdict::wrong_step:
      return "for another step";
  }
  return "unknown";
}

CommandGate::CommandGate(CommandGateConfig config) : config_(std::move(config)) {
  if (config_.torque_limit.size() == 0 || !(config_.torque_limit.array() > 0.0).all()) {
    throw std::invalid_argument("CommandGate: every joint needs a positive torque limit");
  }
  if (!(config_.reject_factor >= 1.0)) throw std::invalid_argument("CommandGate: reject_factor must be >= 1");
}

Verdict CommandGate::check(std::string_view source, std::uint64_t command_step, std::uint64_t expected_step,
                           bool expect_exact_step, const Eigen::Ref<const Eigen::VectorXd>& tau,
                           Eigen::VectorXd& saturated) {
  if (!config_.selected_source.empty() && source != config_.selected_source) return Verdict::wrong_source;
  if (expect_exact_step
          ? command_step != expected_step
          : (command_step > expected_step || (accepted_any_ && command_step < last_accepted_step_))) {
    return Verdict::wrong_step;
  }
  if (tau.size() != config_.torque_limit.size()) return Verdict::bad_size;
  if (!tau.allFinite()) return Verdict::not_finite;
  if ((tau.cwiseAbs().array() > config_.reject_factor * config_.torque_limit.array()).any()) {
    return Verdict::out_of_limits;
  }
  saturated = tau.cwiseMax(-config_.torque_limit).cwiseMin(config_.torque_limit);
  if (saturated != tau) ++saturated_count_;
  last_accepted_step_ = command_step;
  accepted_any_ = true;
  return Verdict::accepted;
}

}  // namespace ntvarm::plant
