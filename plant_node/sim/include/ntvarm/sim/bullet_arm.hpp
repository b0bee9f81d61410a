// The simulated manipulator: a fixed-base Featherstone multibody in Bullet (double precision) built from an
// ntvarm::Model, with every hidden default that would make it differ from the ideal rigid-body plant
// M(q) q'' + V(q', q) q' + G(q) = tau switched off (no damping, no joint-speed clamp, no sleeping, gyroscopic
// term on, one internal step per call).
//
// Integration: each step is one semi-implicit Euler step  qd += dt * qdd(q, qd, tau);  q += dt * qd  with tau
// held over the step. Joint coordinates are the model's: q = 0 is the model's reference configuration and
// positive q turns the link counter-clockwise about its axis (or moves it along the axis).
//
// Mass properties: Bullet puts each link frame at the link's centre of mass with the inertia diagonal in that
// frame. A link with a non-diagonal inertia_com is therefore given a Bullet frame at its centre of mass whose
// axes are the principal axes (principal_inertia); the joint axis, the offsets and the parent-to-child
// rotation are expressed in that frame, so the dynamics are exact (no approximation). Point masses
// (inertia_com = 0) are passed as zero: Bullet needs no positive rotational inertia, it only divides by the
// articulated inertia about each joint axis, which is positive whenever M(q) is.
//
// Joint limits and effort limits in the model are not applied: this is the ideal plant.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>

#include "ntvarm/model/model.hpp"

namespace ntvarm::sim {

struct JointState {
  Eigen::VectorXd q;
  Eigen::VectorXd qd;
};

class BulletArm {
 public:
  /// Throws std::invalid_argument for an invalid model (see ntvarm::validate) or a non-positive/non-finite
  /// dt.
  BulletArm(const Model& model, double dt);
  ~BulletArm();
  BulletArm(BulletArm&&) noexcept;
  BulletArm& operator=(BulletArm&&) noexcept;
  BulletArm(const BulletArm&) = delete;
  BulletArm& operator=(const BulletArm&) = delete;

  std::size_t dof() const;
  double dt() const;
  /// Simulated time: the time set by set_time plus dt times the steps taken since (no accumulated round-off).
  double time() const;
  void set_time(double t);

  /// The model with the current mass properties (after set_link_mass / set_link_inertia).
  const Model& model() const;

  /// Throws std::invalid_argument for wrong sizes or non-finite values. Does not change time().
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);
  JointState state() const;
  /// The same into `out`, reusing its vectors (no allocation once they have the model's size): the plant
  /// node reads the state every step.
  void read_state(JointState& out) const;

  /// Applies the joint torques (forces for prismatic joints) for one step of dt and advances time by dt.
  /// Throws std::invalid_argument for a wrong size or non-finite torque (the state is left unchanged).
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau);

  /// Payload change at run time: the link's mass becomes `mass`; its centre of mass and rotational inertia
  /// about the centre of mass are kept (a point payload added at the centre of mass). The state is kept.
  void set_link_mass(std::size_t link, double mass);
  /// Replaces the link's whole mass properties (link frame). The state is kept.
  void set_link_inertia(std::size_t link, const RigidBodyInertia& inertia);

  /// Link frame in the base frame, read back from Bullet's kinematics at the current q.
  Placement link_placement(std::size_t link) const;
  /// Origin of the model's tool frame in the base frame, from Bullet's kinematics.
  Vec3 tool_position() const;
  /// Kinetic energy as Bullet computes it (links' centre-of-mass velocities and principal inertias).
  double kinetic_energy() const;

 private:
  struct Impl;
  Impl& impl();
  const Impl& impl() const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ntvarm::sim
