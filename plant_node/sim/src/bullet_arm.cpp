#include "ntvarm/sim/bullet_arm.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ntvarm/sim/principal_inertia.hpp"

namespace ntvarm::sim {

namespace {

btVector3 to_bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btQuaternion to_bt_rotation(const Mat3& r) {
  const btMatrix3x3 m(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  btQuaternion q;
  m.getRotation(q);
  return q;
}

// The quantities Bullet wants for one link, in Bullet's frames: each link frame sits at the link's centre of
// mass with axes along the principal axes P_i of its inertia (the model's link axes when inertia_com is
// diagonal).
struct BulletLinkGeometry {
  double mass = 0.0;
  btVector3 principal_moments;
  btQuaternion parent_to_this;    // rotates parent-frame vectors into this frame at q = 0
  btVector3 axis;                 // joint axis in this frame
  btVector3 parent_com_to_pivot;  // in the parent's frame
  btVector3 pivot_to_com;         // in this frame
};

void check_finite(const Eigen::Ref<const Eigen::VectorXd>& v, std::size_t n, const char* what) {
  if (static_cast<std::size_t>(v.size()) != n) {
    throw std::invalid_argument(std::string("BulletArm: ") + what + " has size " + std::to_string(v.size()) +
                                ", the model has " + std::to_string(n) + " joints");
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string("BulletArm: ") + what + "[" + std::to_string(i) +
                                  "] is not finite");
    }
  }
}

}  // namespace

struct BulletArm::Impl {
  Model model;
  double dt = 0.0;
  double start_time = 0.0;
  long long steps = 0;
  std::vector<PrincipalInertia> principal;

  // Declaration order is construction order; ~Impl tears down in reverse after detaching the body.
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::unique_ptr<btMultiBody> body;

  Impl(const Model& m, double step) : model(m), dt(step) {
    const int n = static_cast<int>(model.dof());
    for (const Link& link : model.links) principal.push_back(principal_inertia(link.inertia.inertia_com));

    body = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
    body->setBaseWorldTransform(btTransform::getIdentity());
    for (int i = 0; i < n; ++i) {
      const BulletLinkGeometry g = geometry(static_cast<std::size_t>(i));
      // Bullet takes a parent index per link (-1: the base), the same tree as the model's.
      const int parent = model.parent(static_cast<std::size_t>(i));
      if (model.links[static_cast<std::size_t>(i)].joint_type == JointType::Revolute) {
        body->setupRevolute(i, g.mass, g.principal_moments, parent, g.parent_to_this, g.axis,
                            g.parent_com_to_pivot, g.pivot_to_com, /*disableParentCollision=*/true);
      } else {
        body->setupPrismatic(i, g.mass, g.principal_moments, parent, g.parent_to_this, g.axis,
                             g.parent_com_to_pivot, g.pivot_to_com, /*disableParentCollision=*/true);
      }
    }
    body->finalizeMultiDof();
    // Bullet's defaults for a game engine, each of which would make the plant differ from M q'' + V q' + G =
    // tau.
    body->setLinearDamping(0.0);
    body->setAngularDamping(0.0);
    body->setMaxCoordinateVelocity(1e30);  // default clamps joint speeds at 100 rad/s
    body->setUseGyroTerm(true);
    body->setHasSelfCollision(false);

    world.setGravity(to_bt(model.gravity));  // default is (0, -10, 0)
    world.addMultiBody(body.get());
  }

  ~Impl() { world.removeMultiBody(body.get()); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  BulletLinkGeometry geometry(std::size_t i) const {
    const Link& link = model.links[i];
    const Mat3& p_this = principal[i].axes;
    const int parent = model.parent(i);
    const auto pp = static_cast<std::size_t>(parent);
    const Mat3 p_parent = parent < 0 ? Mat3::Identity() : principal[pp].axes;
    const Vec3 com_parent = parent < 0 ? Vec3::Zero() : model.links[pp].inertia.com;
    // Bullet frame of link i in the model's link frame is (P_i, com_i). At q = 0 the rotation from the Bullet
    // frame of this link to the parent's Bullet frame is P_parent^T R_placement P_this; Bullet wants its
    // inverse.
    BulletLinkGeometry g;
    g.mass = link.inertia.mass;
    g.principal_moments = to_bt(principal[i].moments);
    g.parent_to_this = to_bt_rotation(p_this.transpose() * link.placement.rotation.transpose() * p_parent);
    g.axis = to_bt(p_this.transpose() * link.axis);
    g.parent_com_to_pivot = to_bt(p_parent.transpose() * (link.placement.translation - com_parent));
    g.pivot_to_com = to_bt(p_this.transpose() * link.inertia.com);
    return g;
  }

  // Rewrites the constant link data setupRevolute/setupPrismatic fill (without recounting degrees of
  // freedom), keeping the joint position and velocity.
  void apply_geometry(std::size_t i) {
    const BulletLinkGeometry g = geometry(i);
    btMultibodyLink& link = body->getLink(static_cast<int>(i));
    link.m_mass = g.mass;
    link.m_inertiaLocal = g.principal_moments;
    link.m_zeroRotParentToThis = g.parent_to_this;
    link.m_eVector = g.parent_com_to_pivot;
    link.m_dVector = g.pivot_to_com;
    if (model.links[i].joint_type == JointType::Revolute) {
      link.setAxisTop(0, g.axis);
      link.setAxisBottom(0, g.axis.cross(g.pivot_to_com));
    } else {
      link.setAxisTop(0, btVector3(0, 0, 0));
      link.setAxisBottom(0, g.axis);
      link.m_cachedRotParentToThis =
          g.parent_to_this;  // constant for a prismatic joint; setupPrismatic sets it
    }
    link.updateCacheMultiDof();
  }

  void check_link(std::size_t i, const char* what) const {
    if (i >= model.dof()) {
      throw std::invalid_argument(std::string("BulletArm::") + what + ": link " + std::to_string(i) +
                                  " out of range (the model has " + std::to_string(model.dof()) + " links)");
    }
  }
};

BulletArm::BulletArm(const Model& model, double dt) {
  // An inertia that breaks the triangle inequality still makes a Bullet body (principal moments > 0).
  validate(model, "BulletArm", /*allow_triangle_violation=*/true);
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw std::invalid_argument("BulletArm: step size dt must be positive and finite, got " +
                                std::to_string(dt));
  }
  impl_ = std::make_unique<Impl>(model, dt);
}

BulletArm::~BulletArm() = default;
BulletArm::BulletArm(BulletArm&&) noexcept = default;
BulletArm& BulletArm::operator=(BulletArm&&) noexcept = default;

BulletArm::Impl& BulletArm::impl() {
  if (!impl_) throw std::logic_error("BulletArm: used after being moved from");
  return *impl_;
}
const BulletArm::Impl& BulletArm::impl() const {
  if (!impl_) throw std::logic_error("BulletArm: used after being moved from");
  return *impl_;
}

std::size_t BulletArm::dof() const { return impl().model.dof(); }
double BulletArm::dt() const { return impl().dt; }
double BulletArm::time() const { return impl().start_time + static_cast<double>(impl().steps) * impl().dt; }

void BulletArm::set_time(double t) {
  if (!std::isfinite(t)) throw std::invalid_argument("BulletArm::set_time: time is not finite");
  impl().start_time = t;
  impl().steps = 0;
}

const Model& BulletArm::model() const { return impl().model; }

void BulletArm::set_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qd) {
  Impl& s = impl();
  check_finite(q, s.model.dof(), "q");
  check_finite(qd, s.model.dof(), "qd");
  for (int i = 0; i < static_cast<int>(s.model.dof()); ++i) {
    s.body->setJointPos(i, q[i]);
    s.body->setJointVel(i, qd[i]);
  }
}

JointState BulletArm::state() const {
  JointState st;
  read_state(st);
  return st;
}

void BulletArm::read_state(JointState& out) const {
  const Impl& s = impl();
  const auto n = static_cast<Eigen::Index>(s.model.dof());
  out.q.resize(n);
  out.qd.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    out.q[i] = s.body->getJointPos(static_cast<int>(i));
    out.qd[i] = s.body->getJointVel(static_cast<int>(i));
  }
}

void BulletArm::step(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  Impl& s = impl();
  check_finite(tau, s.model.dof(), "tau");
  // Bullet clears joint torques after every internal step; they are added afresh each call.
  for (int i = 0; i < static_cast<int>(s.model.dof()); ++i) s.body->addJointTorque(i, tau[i]);
  // maxSubSteps = 0: exactly one internal step of dt (the default would substep at 1/60 s).
  s.world.stepSimulation(s.dt, 0, s.dt);
  ++s.steps;
}

void BulletArm::set_link_mass(std::size_t link, double mass) {
  impl().check_link(link, "set_link_mass");
  RigidBodyInertia inertia = impl().model.links[link].inertia;
  inertia.mass = mass;
  set_link_inertia(link, inertia);
}

void BulletArm::set_link_inertia(std::size_t link, const RigidBodyInertia& inertia) {
  Impl& s = impl();
  s.check_link(link, "set_link_inertia");
  Model candidate = s.model;
  candidate.links[link].inertia = inertia;
  validate(candidate, "BulletArm::set_link_inertia", /*allow_triangle_violation=*/true);
  const PrincipalInertia principal = principal_inertia(inertia.inertia_com);
  s.model = std::move(candidate);
  s.principal[link] = principal;
  // This link's Bullet frame may have moved (centre of mass) or turned (principal axes); the children's
  // offsets and rotations are expressed in it.
  s.apply_geometry(link);
  for (std::size_t child = link + 1; child < s.model.dof(); ++child) {
    if (s.model.parent(child) == static_cast<int>(link)) s.apply_geometry(child);
  }
}

Placement BulletArm::link_placement(std::size_t link) const {
  const Impl& s = impl();
  s.check_link(link, "link_placement");
  const int i = static_cast<int>(link);
  const Mat3& p = s.principal[link].axes;
  const Vec3& com = s.model.links[link].inertia.com;
  const btMatrix3x3 r = s.body->localFrameToWorld(i, btMatrix3x3::getIdentity());
  Mat3 base_to_bullet_frame;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) base_to_bullet_frame(row, col) = r[row][col];
  }
  Placement placement;
  placement.rotation = base_to_bullet_frame * p.transpose();
  // The link-frame origin is at -com in link coordinates, i.e. -P^T com in the Bullet frame.
  placement.translation = from_bt(s.body->localPosToWorld(i, to_bt(-(p.transpose() * com))));
  return placement;
}

Vec3 BulletArm::tool_position() const {
  const Model& m = impl().model;
  return link_placement(m.dof() - 1).act_point(m.tool.translation);
}

double BulletArm::kinetic_energy() const {
  const Impl& s = impl();
  // Bullet 3.24 has no getKineticEnergy; the link velocities it integrates are in each link's Bullet frame
  // (centre of mass, principal axes), where the inertia is the diagonal it stores.
  const int n = static_cast<int>(s.model.dof());
  std::vector<btVector3> omega(static_cast<std::size_t>(n) + 1), velocity(static_cast<std::size_t>(n) + 1);
  s.body->compTreeLinkVelocities(omega.data(), velocity.data());
  double energy = 0.0;
  for (int i = 0; i < n; ++i) {
    const btMultibodyLink& link = s.body->getLink(i);
    const btVector3& w = omega[static_cast<std::size_t>(i) + 1];
    const btVector3& v = velocity[static_cast<std::size_t>(i) + 1];
    energy += 0.5 * (link.m_mass * v.dot(v) + w.dot(link.m_inertiaLocal * w));
  }
  return energy;
}

}  // namespace ntvarm::sim
