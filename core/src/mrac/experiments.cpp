#include "ntvarm/mrac/experiments.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ntvarm/mrac/first_order_ntv_mrac.hpp"
#include "ntvarm/mrac/siso_plants.hpp"

namespace ntvarm::mrac {

MracRun run_experiment_5_1(int which, const Experiment51Options& options) {
  if (which != 1 && which != 2) {
    throw std::invalid_argument("run_experiment_5_1: experiment must be 1 or 2, got " +
                                std::to_string(which));
  }
  const SisoPlant plant = which == 1 ? experiment_5_1_plant_1() : experiment_5_1_plant_2();
  // Known lower bounds of b_p: 1/(2 + cos v) >= 1/3 (experiment 1), 2 + sin 4t >= 1 (experiment 2).
  const double plant_b_min = which == 1 ? 1.0 / 3.0 : 1.0;

  FirstOrderReferenceModel model;
  model.a_m = 10.0;
  model.reference = [](double t) { return 20.0 * (1.0 - std::cos(std::numbers::pi * t)); };

  FirstOrderNtvMracParams law;
  law.sigma = options.sigma;
  law.alpha = options.alpha;
  law.projection.enabled = options.projection;
  law.projection.b_min = options.b_min.value_or(plant_b_min);
  const FirstOrderNtvMrac controller(law, plant.output(plant.initial_state));

  const std::string name = "experiment_5_1_" + std::to_string(which) + (options.projection ? "" : "_literal");
  MracRun run = simulate_siso(plant, model, controller, options.simulation, name);
  run.summary.claim = which == 1
                          ? "Section 5.1 experiment 1 (Fig. 5.1): |e| < 0.04, about 2 % of the model output"
                          : "Section 5.1 experiment 2 (Fig. 5.2): |e| within 2 % of the (mean) model output";
  run.summary.transient_end = options.transient_end;
  run.summary.claimed_bound = options.claimed_bound.value_or(0.04);
  evaluate_summary(run, {"error"}, {"y_model"});
  if (which == 2 && !options.claimed_bound) {
    run.summary.claimed_bound = 0.02 * run.summary.mean_abs_model_output;
    evaluate_summary(run, {"error"}, {"y_model"});
  }
  return run;
}

MracRun run_experiment_5_4(bool with_theta_g, const Experiment54Options& options) {
  const SisoPlant plant = experiment_5_4_plant();
  FirstOrderReferenceModel model;
  model.a_m = 10.0;
  model.reference = [](double t) { return 100.0 * std::sin(t); };

  RelativeDegreeOneMracParams law = options.law;
  law.with_theta_g = with_theta_g;
  const RelativeDegreeOneMrac controller(law);

  MracRun run =
      simulate_siso(plant, model, controller, options.simulation,
                    with_theta_g ? "experiment_5_4_with_theta_g" : "experiment_5_4_without_theta_g");
  run.summary.claim = with_theta_g ? "Section 5.4 (Fig. 5.7): |e| <= 0.25, about 2.5 % of the model output"
                                   : "Section 5.4 (Fig. 5.8): without theta_g the error is unacceptable";
  run.summary.transient_end = options.transient_end;
  run.summary.claimed_bound = options.claimed_bound;
  evaluate_summary(run, {"error"}, {"y_model"});
  return run;
}

}  // namespace ntvarm::mrac
