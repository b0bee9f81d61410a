// Dynamics benchmarks against Orocos KDL in the same run:
//   build/bin/bench_dynamics --benchmark_format=json
// Like for like: each KDL solver and its joint arrays are built once outside the timed loop, as ntvarm's
// Data is; both sides get the same state (random_state, fixed seed) in every iteration, recompute
// everything from it (neither caches results between calls), and pass their outputs through DoNotOptimize.
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <random>

#include "../tests/support/kdl_chain.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/filtered_regressor.hpp"
#include "ntvarm/io/robots.hpp"

namespace {

using Eigen::VectorXd;

struct State {
  VectorXd q, qd, qdd;
};

State random_state(const ntvarm::Model& model) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto n = static_cast<Eigen::Index>(model.dof());
  State s{VectorXd(n), VectorXd(n), VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    s.q(i) = 3.0 * u(rng);
    s.qd(i) = 2.0 * u(rng);
    s.qdd(i) = 5.0 * u(rng);
  }
  return s;
}

void register_robot(const std::string& name) {
  const ntvarm::Model model = ntvarm::load_robot(name);
  benchmark::RegisterBenchmark(("rnea/" + name).c_str(), [model](benchmark::State& st) {
    ntvarm::Data data(model);
    const State s = random_state(model);
    for (auto _ : st) benchmark::DoNotOptimize(ntvarm::rnea(model, data, s.q, s.qd, s.qdd).data());
  });
  benchmark::RegisterBenchmark(("crba/" + name).c_str(), [model](benchmark::State& st) {
    ntvarm::Data data(model);
    const State s = random_state(model);
    for (auto _ : st) benchmark::DoNotOptimize(ntvarm::inertia_matrix(model, data, s.q).data());
  });
  benchmark::RegisterBenchmark(("regressor/" + name).c_str(), [model](benchmark::State& st) {
    ntvarm::Data data(model);
    const State s = random_state(model);
    for (auto _ : st) benchmark::DoNotOptimize(ntvarm::regressor(model, data, s.q, s.qd, s.qdd).data());
  });
  benchmark::RegisterBenchmark(("filtered_regressor/" + name).c_str(), [model](benchmark::State& st) {
    ntvarm::FilteredRegressor filter(model, {10.0, 1e-3, {}});
    const State s = random_state(model);
    for (auto _ : st) {
      filter.update(s.q, s.qd, s.qdd);
      benchmark::DoNotOptimize(filter.regressor().data());
    }
  });
  benchmark::RegisterBenchmark(("kdl_rne/" + name).c_str(), [model](benchmark::State& st) {
    const KDL::Chain chain = ntvarm::testing::kdl_chain(model);
    KDL::ChainIdSolver_RNE solver(chain, ntvarm::testing::to_kdl(model.gravity));
    const State s = random_state(model);
    const KDL::JntArray q = ntvarm::testing::to_kdl(s.q), qd = ntvarm::testing::to_kdl(s.qd),
                        qdd = ntvarm::testing::to_kdl(s.qdd);
    KDL::JntArray tau(static_cast<unsigned>(model.dof()));
    const KDL::Wrenches wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero());
    for (auto _ : st) {
      solver.CartToJnt(q, qd, qdd, wrenches, tau);
      benchmark::DoNotOptimize(tau.data.data());
    }
  });
  benchmark::RegisterBenchmark(("kdl_mass/" + name).c_str(), [model](benchmark::State& st) {
    const KDL::Chain chain = ntvarm::testing::kdl_chain(model);
    KDL::ChainDynParam solver(chain, ntvarm::testing::to_kdl(model.gravity));
    const State s = random_state(model);
    const KDL::JntArray q = ntvarm::testing::to_kdl(s.q);
    KDL::JntSpaceInertiaMatrix m(static_cast<unsigned>(model.dof()));
    for (auto _ : st) {
      solver.JntToMass(q, m);
      benchmark::DoNotOptimize(m.data.data());
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"thesis2link", "puma560", "panda"}) register_robot(name);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
