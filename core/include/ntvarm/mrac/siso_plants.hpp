// Example plants of Chapters 2 and 5 as small ODE models (SisoPlant), all starting at rest.
#pragma once

#include <functional>

#include "ntvarm/mrac/siso_closed_loop.hpp"

namespace ntvarm::mrac {

/// First-order LTI plant x' = a_p x + b_p u (2.1), state [x], output x.
SisoPlant first_order_lti_plant(double a_p, double b_p, double initial_output = 0.0);

/// Section 5.1, experiment 1: x'(2 + cos v) + 5x - (1 + cos v)(2 + cos v) = u, v' = x. State [x, v], output
/// x. In the form (5.1): a_p = 5/(2 + cos v), g_p = 1 + cos v, b_p = 1/(2 + cos v) in [1/3, 1].
SisoPlant experiment_5_1_plant_1();

/// y'' + a1(y, t) y' + a0(y, t) y = d/dt[b1(t) u] + b0 u: a second-order plant of relative degree 1. In the
/// thesis's operator notation a coefficient written left of s multiplies after differentiation (a1(y,t) s y)
/// and one written right of s is differentiated with the signal (s b1(t) u).
/// Realized without derivatives of u in observer form: x1 = y, x2 = y' - b1 u, so
///   x1' = x2 + b1 u,   x2' = -a1 (x2 + b1 u) - a0 x1 + b0 u.
/// State [x1, x2] starts at 0 (y(0) = 0 and y'(0) = b1(0) u(0)).
struct RelativeDegreeOneCoefficients {
  std::function<double(double y, double t)> a1;
  std::function<double(double y, double t)> a0;
  std::function<double(double t)> b1;  // high-frequency gain, must not change sign
  double b0 = 1.0;
};
SisoPlant second_order_relative_degree_one_plant(const RelativeDegreeOneCoefficients& coefficients);

/// Section 5.1, experiment 2: (s^2 - 0.6|y| s + 0.2|y| sin 4t) y = [s(2 + sin 4t) + 1] u.
SisoPlant experiment_5_1_plant_2();

/// Section 5.4: (s^2 - 6s + 2 sin 4t) y = [s(2 + sin 4t) + 1] u (open-loop unstable).
SisoPlant experiment_5_4_plant();

}  // namespace ntvarm::mrac
