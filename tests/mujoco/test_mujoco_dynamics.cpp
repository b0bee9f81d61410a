// MuJoCo 2.2.2 as an independent oracle for RNEA and CRBA on the Panda: it parses robots/panda.urdf with its
// own URDF reader and computes inverse dynamics and the joint-space mass matrix with its own recursions.
// MuJoCo's compiler stores each body inertia as principal moments and a quaternion from its own iterative
// eigen-solver, which reproduces the URDF inertia only to ~1e-6 (link 1, whose two large moments nearly
// coincide): the algorithms are compared on the inertias as MuJoCo compiled them (taken into a copy of our
// model), and those are checked against the URDF's separately.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> load_mujoco(const std::string& path) {
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!m) ADD_FAILURE() << "MuJoCo could not load " << path << ": " << error;
  return m;
}

class MujocoPanda : public ::testing::Test {
 protected:
  void SetUp() override {
    mj = load_mujoco(ntvarm::shipped_robot_path("panda"));
    ASSERT_TRUE(mj);
    data.reset(mj_makeData(mj.get()));
    ASSERT_EQ(mj->nv, static_cast<int>(model.dof()));
    ASSERT_EQ(mj->nq, mj->nv);
    // Our joint i is MuJoCo's dof dof_of[i], matched by name (MuJoCo's order is its own body tree's).
    for (const ntvarm::Link& link : model.links) {
      const int joint = mj_name2id(mj.get(), mjOBJ_JOINT, link.joint_name.c_str());
      ASSERT_GE(joint, 0) << link.joint_name << " is not a MuJoCo joint";
      ASSERT_EQ(mj->jnt_type[joint], mjJNT_HINGE) << link.joint_name;
      ASSERT_EQ(mj->jnt_qposadr[joint], mj->jnt_dofadr[joint]);
      dof_of.push_back(mj->jnt_dofadr[joint]);
    }
    // mj_rne and mj_crb leave out passive forces, but armature enters M: it must be zero for rigid bodies.
    for (int i = 0; i < mj->nv; ++i) {
      ASSERT_EQ(mj->dof_armature[i], 0.0);
      ASSERT_EQ(mj->dof_damping[i], 0.0);
      ASSERT_EQ(mj->dof_frictionloss[i], 0.0);
    }
    // The URDF carries no gravity: both sides must default to the same vector.
    for (int k = 0; k < 3; ++k) ASSERT_EQ(mj->opt.gravity[k], model.gravity(k)) << "gravity component " << k;

    compiled = model;
    for (std::size_t i = 0; i < model.dof(); ++i) {
      const int joint = mj_name2id(mj.get(), mjOBJ_JOINT, model.links[i].joint_name.c_str());
      const int body = mj->jnt_bodyid[joint];
      ntvarm::RigidBodyInertia& inertia = compiled.links[i].inertia;
      inertia.mass = mj->body_mass[body];
      mjtNum rotation[9];  // principal axes in the body (= URDF link) frame, row-major
      mju_quat2Mat(rotation, mj->body_iquat + 4 * body);
      const Eigen::Matrix3d axes = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation);
      const Eigen::Vector3d moments = Eigen::Map<const Eigen::Vector3d>(mj->body_inertia + 3 * body);
      inertia.inertia_com = axes * moments.asDiagonal() * axes.transpose();
      inertia.com = Eigen::Map<const Eigen::Vector3d>(mj->body_ipos + 3 * body);
      // The joint sits at the body origin and its axis is in the body frame, as in the URDF link frame.
      ASSERT_EQ(mju_norm3(mj->jnt_pos + 3 * joint), 0.0) << model.links[i].joint_name;
    }
    compiled_data = std::make_unique<ntvarm::Data>(compiled);
  }

  // (q, qd, qdd) in our joint order, written into MuJoCo's.
  void set_state(const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
    for (std::size_t i = 0; i < dof_of.size(); ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      data->qpos[dof_of[i]] = q(e);
      data->qvel[dof_of[i]] = qd(e);
      data->qacc[dof_of[i]] = qdd(e);
    }
    mj_kinematics(mj.get(), data.get());
    mj_comPos(mj.get(), data.get());
  }

  VectorXd mujoco_inverse_dynamics() {
    mj_comVel(mj.get(), data.get());
    std::vector<mjtNum> out(static_cast<std::size_t>(mj->nv));
    mj_rne(mj.get(), data.get(), 1, out.data());
    VectorXd tau(static_cast<Eigen::Index>(dof_of.size()));
    for (std::size_t i = 0; i < dof_of.size(); ++i) tau(static_cast<Eigen::Index>(i)) = out[dof_of[i]];
    return tau;
  }

  MatrixXd mujoco_mass_matrix() {
    mj_crb(mj.get(), data.get());
    std::vector<mjtNum> full(static_cast<std::size_t>(mj->nv * mj->nv));
    mj_fullM(mj.get(), full.data(), data->qM);
    const auto n = static_cast<Eigen::Index>(dof_of.size());
    MatrixXd m(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        m(i, j) = full[static_cast<std::size_t>(dof_of[i] * mj->nv + dof_of[j])];
    return m;
  }

  const ntvarm::Model model = ntvarm::load_robot("panda");
  ntvarm::Model compiled;  // model with the inertias as MuJoCo compiled them
  std::unique_ptr<ntvarm::Data> compiled_data;
  std::unique_ptr<mjModel, ModelDeleter> mj;
  std::unique_ptr<mjData, DataDeleter> data;
  std::vector<int> dof_of;
};

std::string text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

struct State {
  VectorXd q, qd, qdd;
};

std::vector<State> random_states(Eigen::Index n, int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<State> states;
  for (int k = 0; k < count; ++k) {
    State s{VectorXd(n), VectorXd(n), VectorXd(n)};
    for (Eigen::Index i = 0; i < n; ++i) {
      s.q(i) = 3.0 * u(rng);
      s.qd(i) = 2.0 * u(rng);
      s.qdd(i) = 5.0 * u(rng);
    }
    states.push_back(s);
  }
  return states;
}

// Both sides are double-precision O(n) recursions of ~10^3 operations on the same inertias (rounding
// ~1e-14 of the largest term), so 1e-8 of the scale is far above rounding and far below a modelling
// difference (a 1e-6 relative change of one link's mass fails, OracleSeesASmallMassChange).
constexpr double kRelativeTolerance = 1e-8;

// MuJoCo reads the same URDF on its own: masses exactly (decimal to double), centres of mass to rounding
// (it passes them through its frame arithmetic; 1e-12 m is far from any real error), inertias to its
// eigen-solver's accuracy, measured at 6.5e-7 of link 1's largest moment; 2e-6 leaves room for another
// platform's rounding while a wrong sign or a lost product of inertia (>= 2e-4 of it here) still fails.
TEST_F(MujocoPanda, MujocoReadsTheSameInertias) {
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const ntvarm::RigidBodyInertia& urdf = model.links[i].inertia;
    const ntvarm::RigidBodyInertia& theirs = compiled.links[i].inertia;
    EXPECT_EQ(theirs.mass, urdf.mass) << model.links[i].name;
    EXPECT_LE((theirs.com - urdf.com).cwiseAbs().maxCoeff(), 1e-12) << model.links[i].name;
    EXPECT_LE((theirs.inertia_com - urdf.inertia_com).cwiseAbs().maxCoeff(),
              2e-6 * urdf.inertia_com.cwiseAbs().maxCoeff())
        << model.links[i].name << "\nurdf\n"
        << urdf.inertia_com << "\nmujoco\n"
        << theirs.inertia_com;
  }
}

TEST_F(MujocoPanda, RneaMatchesMujocoInverseDynamics) {
  double worst = 0.0;  // largest error relative to the scale, recorded in the test's XML output
  for (const State& s : random_states(static_cast<Eigen::Index>(model.dof()), 20)) {
    set_state(s.q, s.qd, s.qdd);
    const VectorXd theirs = mujoco_inverse_dynamics();
    const VectorXd mine = ntvarm::rnea(compiled, *compiled_data, s.q, s.qd, s.qdd);
    const double scale = std::max(1.0, theirs.cwiseAbs().maxCoeff());
    worst = std::max(worst, (mine - theirs).cwiseAbs().maxCoeff() / scale);
    EXPECT_LE((mine - theirs).cwiseAbs().maxCoeff(), kRelativeTolerance * scale)
        << "q = " << s.q.transpose() << "\nours   " << mine.transpose() << "\nmujoco " << theirs.transpose();
  }
  RecordProperty("worst_relative_error", text(worst));
}

TEST_F(MujocoPanda, CrbaMatchesMujocoMassMatrix) {
  double worst = 0.0;  // largest error relative to the scale, recorded in the test's XML output
  for (const State& s : random_states(static_cast<Eigen::Index>(model.dof()), 20)) {
    set_state(s.q, s.qd, s.qdd);
    const MatrixXd theirs = mujoco_mass_matrix();
    const MatrixXd mine = ntvarm::inertia_matrix(compiled, *compiled_data, s.q);
    const double scale = std::max(1.0, theirs.cwiseAbs().maxCoeff());
    worst = std::max(worst, (mine - theirs).cwiseAbs().maxCoeff() / scale);
    EXPECT_LE((mine - theirs).cwiseAbs().maxCoeff(), kRelativeTolerance * scale)
        << "q = " << s.q.transpose() << "\nours\n"
        << mine << "\nmujoco\n"
        << theirs;
  }
  RecordProperty("worst_relative_error", text(worst));
}

// The oracle must be able to disagree: a 1e-6 relative change of one link's mass is seen by both checks.
TEST_F(MujocoPanda, OracleSeesASmallMassChange) {
  ntvarm::Model perturbed = compiled;
  perturbed.links[3].inertia.mass *= 1.0 + 1e-6;
  ntvarm::Data perturbed_data(perturbed);
  const State s = random_states(static_cast<Eigen::Index>(model.dof()), 1).front();
  set_state(s.q, s.qd, s.qdd);
  const VectorXd tau = mujoco_inverse_dynamics();
  const MatrixXd m = mujoco_mass_matrix();
  const double tau_error =
      (ntvarm::rnea(perturbed, perturbed_data, s.q, s.qd, s.qdd) - tau).cwiseAbs().maxCoeff();
  const double m_error = (ntvarm::inertia_matrix(perturbed, perturbed_data, s.q) - m).cwiseAbs().maxCoeff();
  EXPECT_GT(tau_error, kRelativeTolerance * std::max(1.0, tau.cwiseAbs().maxCoeff()));
  EXPECT_GT(m_error, kRelativeTolerance * std::max(1.0, m.cwiseAbs().maxCoeff()));
}

}  // namespace
