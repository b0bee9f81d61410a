// The cost of one Bullet plant step, per robot (the plant's share of a lockstep period):
//   build/bin/bench_plant --benchmark_format=json
// A small sinusoidal torque on every joint keeps the arm moving, as in a run, so the solver does real work.
#include <benchmark/benchmark.h>

#include <cmath>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/sim/bullet_arm.hpp"

namespace {

void register_robot(const std::string& name) {
  const ntvarm::Model model = ntvarm::load_robot(name);
  benchmark::RegisterBenchmark(("bullet_step/" + name).c_str(), [model](benchmark::State& st) {
    ntvarm::sim::BulletArm arm(model, 1e-3);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
    long k = 0;
    for (auto _ : st) {
      tau.setConstant(0.1 * std::sin(1e-3 * static_cast<double>(k++)));
      arm.step(tau);
      benchmark::DoNotOptimize(arm);
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"thesis2link", "puma560", "panda"}) register_robot(name);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
