#include "ntvarm/mrac/siso_plants.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::mrac {

SisoPlant first_order_lti_plant(double a_p, double b_p, double initial_output) {
  if (!std::isfinite(a_p) || !std::isfinite(b_p) || !std::isfinite(initial_output)) {
    throw std::invalid_argument("first_order_lti_plant: a_p, b_p and initial_output must be finite");
  }
  SisoPlant plant;
  plant.name = "first_order_lti";
  plant.initial_state = Eigen::VectorXd::Constant(1, initial_output);
  plant.output = [](const Eigen::VectorXd& x) { return x(0); };
  plant.derivative = [a_p, b_p](double, const Eigen::VectorXd& x, double u) {
    return Eigen::VectorXd::Constant(1, a_p * x(0) + b_p * u);
  };
  return plant;
}

SisoPlant experiment_5_1_plant_1() {
  SisoPlant plant;
  plant.name = "experiment_5_1_plant_1";
  plant.initial_state = Eigen::VectorXd::Zero(2);
  plant.output = [](const Eigen::VectorXd& x) { return x(0); };
  plant.derivative = [](double, const Eigen::VectorXd& s, double u) {
    const double x = s(0);
    const double c = std::cos(s(1));
    Eigen::VectorXd ds(2);
    ds(0) = (u + (1.0 + c) * (2.0 + c) - 5.0 * x) / (2.0 + c);
    ds(1) = x;
    return ds;
  };
  return plant;
}

SisoPlant second_order_relative_degree_one_plant(const RelativeDegreeOneCoefficients& k) {
  if (!k.a1 || !k.a0 || !k.b1) {
    throw std::invalid_argument("second_order_relative_degree_one_plant: a1, a0 and b1 must be set");
  }
  if (!std::isfinite(k.b0))
    throw std::invalid_argument("second_order_relative_degree_one_plant: b0 not finite");
  SisoPlant plant;
  plant.name = "second_order_relative_degree_one";
  plant.initial_state = Eigen::VectorXd::Zero(2);
  plant.output = [](const Eigen::VectorXd& x) { return x(0); };
  plant.derivative = [k](double t, const Eigen::VectorXd& x, double u) {
    const double y = x(0);
    const double y_dot = x(1) + k.b1(t) * u;
    Eigen::VectorXd dx(2);
    dx(0) = y_dot;
    dx(1) = -k.a1(y, t) * y_dot - k.a0(y, t) * y + k.b0 * u;
    return dx;
  };
  return plant;
}

SisoPlant experiment_5_1_plant_2() {
  RelativeDegreeOneCoefficients k;
  k.a1 = [](double y, double) { return -0.6 * std::abs(y); };
  k.a0 = [](double y, double t) { return 0.2 * std::abs(y) * std::sin(4.0 * t); };
  k.b1 = [](double t) { return 2.0 + std::sin(4.0 * t); };
  k.b0 = 1.0;
  SisoPlant plant = second_order_relative_degree_one_plant(k);
  plant.name = "experiment_5_1_plant_2";
  return plant;
}

SisoPlant experiment_5_4_plant() {
  RelativeDegreeOneCoefficients k;
  k.a1 = [](double, double) { return -6.0; };
  k.a0 = [](double, double t) { return 2.0 * std::sin(4.0 * t); };
  k.b1 = [](double t) { return 2.0 + std::sin(4.0 * t); };
  k.b0 = 1.0;
  SisoPlant plant = second_order_relative_degree_one_plant(k);
  plant.name = "experiment_5_4_plant";
  return plant;
}

}  // namespace ntvarm::mrac
