// How a continuous adaptive law X' = -c X + F (a leakage c >= 0 and a gradient drive F) is stepped over one
// sample period h when the controller runs at a fixed rate with the torque held between samples. The thesis
// gives its laws in continuous time ((5.30), (6.13), (4.17)) and says only that they are "implemented
// numerically" (Section 6.4); these are the four readings of that sentence:
//  - previous_sample_euler: X_k = X_{k-1} + h (-c_{k-1} X_{k-1} + F_{k-1}); the torque of sample k uses X_k,
//    which has not seen sample k (a one-sample delay in the adaptive loop; a fixed-step forward-Euler
//    simulation of the closed loop).
//  - current_sample_euler:  X_k = X_{k-1} + h (-c_k X_{k-1} + F_k); explicit, but on the newest sample.
//  - implicit_euler:        X_k = (X_{k-1} + h F_k) / (1 + h c_k); backward Euler in the leakage.
//  - exact_hold:            X_k = exp(-h c_k) X_{k-1} + h phi(h c_k) F_k, phi(x) = (1 - e^-x)/x: the exact
//    solution with c and F held over the sample.
// With c = 0 the last three coincide. Scenario files name them (enum_names below).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>

namespace ntvarm {

enum class AdaptiveLawIntegration {
  previous_sample_euler = 0,
  implicit_euler = 1,
  exact_hold = 2,
  current_sample_euler = 3,
};

/// The names configuration files use (config/field.hpp: enums travel by name).
inline auto enum_names(AdaptiveLawIntegration) {
  using I = AdaptiveLawIntegration;
  return std::array{std::pair{I::previous_sample_euler, "previous_sample_euler"},
                    std::pair{I::current_sample_euler, "current_sample_euler"},
                    std::pair{I::implicit_euler, "implicit_euler"}, std::pair{I::exact_hold, "exact_hold"}};
}

/// The four, in the order of the list above.
const std::array<AdaptiveLawIntegration, 4>& adaptive_law_integrations();

/// "previous_sample_euler", "current_sample_euler", "implicit_euler", "exact_hold".
std::string to_string(AdaptiveLawIntegration integration);
/// Also accepts "forward_euler" (= previous_sample_euler); throws std::invalid_argument for another name.
AdaptiveLawIntegration parse_adaptive_law_integration(const std::string& name);
/// 0 previous_sample_euler, 1 implicit_euler, 2 exact_hold, 3 current_sample_euler; else
/// std::invalid_argument.
AdaptiveLawIntegration adaptive_law_integration_from_code(double code);

/// Whether the variant evaluates c and F at the previous sample.
inline bool uses_previous_sample(AdaptiveLawIntegration i) {
  return i == AdaptiveLawIntegration::previous_sample_euler;
}

/// One step of X' = -c X + F over h with a scalar leakage (the caller passes the sample's c and F).
void step_leaky_law(AdaptiveLawIntegration integration, double h, double c, const Eigen::MatrixXd& forcing,
                    Eigen::MatrixXd& x);
/// The same with one leakage per entry (x, c, forcing of equal size).
void step_leaky_law(AdaptiveLawIntegration integration, double h, const Eigen::VectorXd& c,
                    const Eigen::VectorXd& forcing, Eigen::VectorXd& x);

}  // namespace ntvarm
