// Decides whether a joint command that arrived on the wire may drive the arm. Pure logic, no DDS: the plant
// node feeds it what it received and applies only what it accepts, so nothing on the wire can make the node
// die or drive the arm wild.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

namespace ntvarm::plant {

enum class Verdict { accepted, bad_size, not_finite, out_of_limits, wrong_source, wrong_step };

std::string_view describe(Verdict verdict);

struct CommandGateConfig {
  Eigen::VectorXd torque_limit;  // per joint, > 0; applied torques are saturated to +-limit
  // A command whose magnitude exceeds reject_factor * limit on any joint is not a controller asking for a bit
  // too much but garbage: it is rejected instead of saturated.
  double reject_factor = 10.0;
  std::string selected_source;  // empty: accept any source
};

class CommandGate {
 public:
  explicit CommandGate(CommandGateConfig config);

  /// Checks one command answering `command_step` from `source`, for the plant currently at `expected_step`
  /// (lockstep: must be equal; pass expect_exact_step = false in realtime mode, where any step not older than
  /// the last accepted one is fine). On acceptance `saturated` holds the torque clipped to the limits.
  Verdict check(std::string_view source, std::uint64_t command_step, std::uint64_t expected_step,
                bool expect_exact_step, const Eigen::Ref<const Eigen::VectorXd>& tau,
                Eigen::VectorXd& saturated);

  void select_source(std::string source) { config_.selected_source = std::move(source); }
  const std::string& selected_source() const { return config_.selected_source; }
  const Eigen::VectorXd& torque_limit() const { return config_.torque_limit; }
  /// Number of accepted commands that needed saturation.
  std::uint64_t saturated_count() const { return saturated_count_; }

 private:
  CommandGateConfig config_;
  std::uint64_t last_accepted_step_ = 0;
  bool accepted_any_ = false;
  std::uint64_t saturated_count_ = 0;
};

}  // namespace ntvarm::plant
