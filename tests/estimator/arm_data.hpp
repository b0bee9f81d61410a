// Data for the estimator tests: the thesis's two-link arm integrated by RK4 at 1 ms under a known torque,
// turned into filtered-regressor rows for link 2 with the planar selection (zeta = [Izz, m, mcx, mcy]).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <random>
#include <vector>

#include "ntvarm/estimation/parameter_selection.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::test {

struct Sample {
  double t = 0.0;
  Eigen::VectorXd q, qd, tau;
};

/// Torque applied from (t, q, qd) on; the model the plant integrates is passed for gravity compensation.
using TorqueLaw =
    std::function<Eigen::VectorXd(const Model&, double, const Eigen::VectorXd&, const Eigen::VectorXd&)>;

/// Integrates `plant` (RK4, step dt) for `duration` from (q0, qd0); returns the samples k = 0..steps.
/// `plant_at` may switch the plant model over time (e.g. a payload change); it defaults to `plant`.
std::vector<Sample> simulate(const Model& plant, const TorqueLaw& torque, double duration, double dt,
                             const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                             const std::function<const Model&(double)>& plant_at = {});

/// PD tracking of a multi-sine reference on both joints plus gravity compensation: a bounded, persistently
/// exciting motion over +-1 rad.
Eigen::VectorXd exciting_torque(const Model& model, double t, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qd);

/// The planar parameters [Izz, m, mcx, mcy] of link `link` of `model`.
Eigen::VectorXd planar_zeta(const Model& model, int link = 1);

/// Adds uniform noise (+-q_noise on q, +-qd_noise on qd) to the measured state of every sample.
std::vector<Sample> with_noise(std::vector<Sample> samples, double q_noise, double qd_noise, unsigned seed);

}  // namespace ntvarm::test
