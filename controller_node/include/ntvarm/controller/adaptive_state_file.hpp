// A saved adaptive state (Controller::adaptive_state; "training", Section 5.3) as the controller node writes
// it: one finite number a line (blank lines and a trailing CR ignored). The controller's --load-state and the
// launcher's check of initial_controller_state read it the same way.
#pragma once

#include <Eigen/Core>
#include <string>

namespace ntvarm::controller {

/// At most this many values: a longer file is not a saved state.
inline constexpr std::size_t kMaxAdaptiveStateValues = 100000;

/// Throws std::invalid_argument "PATH:LINE: not a saved adaptive state (...)" for a line that is not one
/// finite number (trailing characters included), "PATH: too many values", or "cannot read PATH".
Eigen::VectorXd read_adaptive_state(const std::string& path);

}  // namespace ntvarm::controller
