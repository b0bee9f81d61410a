// Dynamics benchmarks against Orocos KDL (every robot) and MuJoCo (the Panda, from robots/panda.urdf) in
// the same run:
//   build/bin/bench_dynamics --benchmark_format=json
// Like for like: each KDL solver and its joint arrays, and MuJoCo's mjModel/mjData, are built once outside
// the timed loop, as ntvarm's Data is; every side gets the same state (random_state, fixed seed) in every
// iteration, recomputes everything from it (none caches results between calls), and passes its outputs
// through DoNotOptimize. MuJoCo's inverse dynamics is mj_kinematics, mj_comPos, mj_comVel and mj_rne with
// acceleration; its mass matrix is mj_kinematics, mj_comPos, mj_crb and mj_fullM (ours returns a dense
// matrix too).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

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

struct MujocoDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// MuJoCo's model and data for a shipped URDF robot, with the state written into its joint order (matched
// to ours by joint name).
struct MujocoPeer {
  std::unique_ptr<mjModel, MujocoDeleter> model;
  std::unique_ptr<mjData, MujocoDeleter> data;

  MujocoPeer(const std::string& name, const ntvarm::Model& ours, const State& s) {
    char error[1000] = "";
    model.reset(mj_loadXML(ntvarm::shipped_robot_path(name).c_str(), nullptr, error, sizeof error));
    if (!model) throw std::runtime_error("MuJoCo cannot load " + name + ": " + error);
    data.reset(mj_makeData(model.get()));
    for (int k = 0; k < 3; ++k) model->opt.gravity[k] = ours.gravity(k);
    for (std::size_t i = 0; i < ours.dof(); ++i) {
      const int joint = mj_name2id(model.get(), mjOBJ_JOINT, ours.links[i].joint_name.c_str());
      if (joint < 0) throw std::runtime_error("MuJoCo has no joint " + ours.links[i].joint_name);
      const int dof = model->jnt_dofadr[joint];
      const auto e = static_cast<Eigen::Index>(i);
      data->qpos[model->jnt_qposadr[joint]] = s.q(e);
      data->qvel[dof] = s.qd(e);
      data->qacc[dof] = s.qdd(e);
    }
  }
};

void register_mujoco(const std::string& name) {
  const ntvarm::Model model = ntvarm::load_robot(name);
  benchmark::RegisterBenchmark(("mujoco_rne/" + name).c_str(), [model, name](benchmark::State& st) {
    const MujocoPeer peer(name, model, random_state(model));
    mjModel* m = peer.model.get();
    mjData* d = peer.data.get();
    std::vector<mjtNum> tau(static_cast<std::size_t>(m->nv));
    for (auto _ : st) {
      mj_kinematics(m, d);
      mj_comPos(m, d);
      mj_comVel(m, d);
      mj_rne(m, d, 1, tau.data());
      benchmark::DoNotOptimize(tau.data());
    }
  });
  benchmark::RegisterBenchmark(("mujoco_mass/" + name).c_str(), [model, name](benchmark::State& st) {
    const MujocoPeer peer(name, model, random_state(model));
    mjModel* m = peer.model.get();
    mjData* d = peer.data.get();
    std::vector<mjtNum> mass(static_cast<std::size_t>(m->nv * m->nv));
    for (auto _ : st) {
      mj_kinematics(m, d);
      mj_comPos(m, d);
      mj_crb(m, d);
      mj_fullM(m, mass.data(), d->qM);
      benchmark::DoNotOptimize(mass.data());
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"thesis2link", "puma560", "panda"}) register_robot(name);
  register_mujoco("panda");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
