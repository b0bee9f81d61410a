#include "ntvarm/control/adaptive_law_integration.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm {
namespace {

// (1 - e^-x)/x, accurate near 0.
double phi(double x) { return x < 1e-8 ? 1.0 - 0.5 * x : -std::expm1(-x) / x; }

}  // namespace

const std::array<AdaptiveLawIntegration, 4>& adaptive_law_integrations() {
  static const std::array<AdaptiveLawIntegration, 4> all = {
      AdaptiveLawIntegration::previous_sample_euler, AdaptiveLawIntegration::current_sample_euler,
      AdaptiveLawIntegration::implicit_euler, AdaptiveLawIntegration::exact_hold};
  return all;
}

std::string to_string(AdaptiveLawIntegration integration) {
  switch (integration) {
    case AdaptiveLawIntegration::previous_sample_euler:
      return "previous_sample_euler";
    case AdaptiveLawIntegration::current_sample_euler:
      return "current_sample_euler";
    case AdaptiveLawIntegration::implicit_euler:
      return "implicit_euler";
    case AdaptiveLawIntegration::exact_hold:
      return "exact_hold";
  }
  throw std::invalid_argument("unknown AdaptiveLawIntegration value");
}

AdaptiveLawIntegration parse_adaptive_law_integration(const std::string& name) {
  if (name == "forward_euler") return AdaptiveLawIntegration::previous_sample_euler;
  for (AdaptiveLawIntegration i : adaptive_law_integrations()) {
    if (to_string(i) == name) return i;
  }
  throw std::invalid_argument("unknown law integration '" + name +
                              "' (known: previous_sample_euler (forward_euler), current_sample_euler, "
                              "implicit_euler, exact_hold)");
}

AdaptiveLawIntegration adaptive_law_integration_from_code(double code) {
  for (AdaptiveLawIntegration i : adaptive_law_integrations()) {
    if (code == static_cast<double>(static_cast<int>(i))) return i;
  }
  throw std::invalid_argument(
      "law integration code must be 0 (previous_sample_euler), 1 (implicit_euler), 2 (exact_hold) or 3 "
      "(current_sample_euler)");
}

void step_leaky_law(AdaptiveLawIntegration integration, double h, double c, const Eigen::MatrixXd& forcing,
                    Eigen::MatrixXd& x) {
  switch (integration) {
    case AdaptiveLawIntegration::previous_sample_euler:
    case AdaptiveLawIntegration::current_sample_euler:
      x += h * (forcing - c * x);
      return;
    case AdaptiveLawIntegration::implicit_euler:
      x = (x + h * forcing) / (1.0 + h * c);
      return;
    case AdaptiveLawIntegration::exact_hold:
      x = std::exp(-h * c) * x + h * phi(h * c) * forcing;
      return;
  }
  throw std::invalid_argument("unknown AdaptiveLawIntegration value");
}

void step_leaky_law(AdaptiveLawIntegration integration, double h, const Eigen::VectorXd& c,
                    const Eigen::VectorXd& forcing, Eigen::VectorXd& x) {
  switch (integration) {
    case AdaptiveLawIntegration::previous_sample_euler:
    case AdaptiveLawIntegration::current_sample_euler:
      x += h * (forcing - c.cwiseProduct(x));
      return;
    case AdaptiveLawIntegration::implicit_euler:
      x = (x + h * forcing).cwiseQuotient((1.0 + h * c.array()).matrix());
      return;
    case AdaptiveLawIntegration::exact_hold:
      for (Eigen::Index i = 0; i < x.size(); ++i)
        x(i) = std::exp(-h * c(i)) * x(i) + h * phi(h * c(i)) * forcing(i);
      return;
  }
  throw std::invalid_argument("unknown AdaptiveLawIntegration value");
}

}  // namespace ntvarm
