// The controller types a controller node can host: everything make_controller() knows, the thesis's
// Chapter-6 law under `performance_adaptive` (built here while the core factory does not register it), and,
// only when asked for, test-only types that misbehave on purpose.
//
// performance_adaptive keys (PerformanceAdaptiveParams; all optional):
//   k, lambda:            1 or n values, the diagonals of K and Lambda (6.12)
//   alpha_m, alpha_v, alpha_g: 1 value (constant alpha) or 3 (steady, transient, time constant; Section 6.4)
//   sigma_0, sigma_1:     sigma = sigma_0 + sigma_1 |q'| (6.13)
//   integration:          0 previous_sample_euler (default), 1 implicit_euler, 2 exact_hold,
//                         3 current_sample_euler (control/adaptive_law_integration.hpp)
//   zeta_reference, torque_limit: 1 value each
//   initial_A:            n (n + n^2 + 1) values, column-major
// Test-only type (allow_test_types): nan_after {after: N, plus pd_gravity's keys}: a PD + gravity law whose
// (N+1)-th update after construction returns NaN torques, and every later one too.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/control/controller_factory.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::controller {

/// Type names make_node_controller() accepts (test-only types only with allow_test_types).
std::vector<std::string> node_controller_types(bool allow_test_types);

/// Throws std::invalid_argument for an unknown type or key, a wrong value size or a non-finite value.
std::unique_ptr<Controller> make_node_controller(const std::string& type, const Model& model,
                                                 const ControllerParams& params, bool allow_test_types);

}  // namespace ntvarm::controller
