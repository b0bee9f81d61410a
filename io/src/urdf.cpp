#include "ntvarm/io/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ntvarm {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& link, const std::string& field,
                       const std::string& what) {
  throw std::invalid_argument(path + ": link '" + link + "': " + field + ": " + what);
}

// urdfdom reports why it rejects a file only through console_bridge, and for some errors (an unparsable
// <inertial>) it logs the error but still returns a model with that link's mass set to zero. Collect the
// error messages so that any of them fails the load, with urdfdom's words in the exception. console_bridge's
// handler is process-wide, so loading is not safe to run concurrently from several threads (it never happens
// in a control loop).
class UrdfdomMessages final : public console_bridge::OutputHandler {
 public:
  UrdfdomMessages() { console_bridge::useOutputHandler(this); }
  ~UrdfdomMessages() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomMessages(const UrdfdomMessages&) = delete;
  UrdfdomMessages& operator=(const UrdfdomMessages&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!errors_.empty()) errors_ += "; ";
    errors_ += text;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

Placement to_placement(const urdf::Pose& pose) {
  Placement p;
  const urdf::Rotation& r = pose.rotation;
  p.rotation = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  p.translation = Vec3(pose.position.x, pose.position.y, pose.position.z);
  return p;
}

// Mass properties of one URDF link in its own frame (all zero for a frame without an inertial).
RigidBodyInertia link_inertia(const std::string& path, const urdf::Link& link) {
  RigidBodyInertia body;
  if (!link.inertial) return body;
  const urdf::Inertial& in = *link.inertial;
  Mat3 inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Placement frame = to_placement(in.origin);  // the centre-of-mass frame in the link frame
  body.mass = in.mass;
  body.com = frame.translation;
  body.inertia_com = frame.rotation * inertia * frame.rotation.transpose();
  if (!std::isfinite(in.mass) || in.mass < 0.0) {
    fail(path, link.name, "mass", "must be positive and finite, got " + std::to_string(in.mass));
  }
  if (in.mass == 0.0) {
    if (!inertia.allFinite() || inertia.norm() != 0.0) {
      fail(path, link.name, "inertia", "a link with zero mass must have zero inertia");
    }
    return body;
  }
  // The same physical checks as for a model link, reported with this URDF link's name.
  Model single;
  Link as_link;
  as_link.name = link.name;
  as_link.inertia = body;
  single.links = {as_link};
  validate(single, path);
  return body;
}

// Mass properties of several bodies already expressed in one frame, combined (parallel-axis theorem).
RigidBodyInertia combine(const std::vector<RigidBodyInertia>& parts) {
  RigidBodyInertia total;
  Vec3 first_moment = Vec3::Zero();
  for (const auto& p : parts) {
    total.mass += p.mass;
    first_moment += p.mass * p.com;
  }
  if (total.mass <= 0.0) return total;
  total.com = first_moment / total.mass;
  for (const auto& p : parts) {
    const Vec3 d = p.com - total.com;
    total.inertia_com += p.inertia_com + p.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return total;
}

RigidBodyInertia expressed_in_parent(const RigidBodyInertia& body, const Placement& frame) {
  RigidBodyInertia r = body;
  r.com = frame.act_point(body.com);
  r.inertia_com = frame.rotation * body.inertia_com * frame.rotation.transpose();
  return r;
}

struct MovingJoint {
  const urdf::Joint* joint;
  Placement origin;  // joint frame in the frame of the body it leaves
};

// The links welded together by fixed joints starting at `primary`, and the moving joints leaving them.
struct Body {
  std::vector<const urdf::Link*> members;
  std::vector<Placement> member_frames;  // in the primary link's frame
  std::vector<MovingJoint> moving;
  bool is_chain = true;  // every member has at most one fixed child
};

Body collect_body(const std::string& path, const urdf::ModelInterface& urdf, const urdf::Link& primary) {
  Body body;
  std::vector<std::pair<const urdf::Link*, Placement>> stack = {{&primary, Placement::identity()}};
  while (!stack.empty()) {
    const auto [link, frame] = stack.back();
    stack.pop_back();
    body.members.push_back(link);
    body.member_frames.push_back(frame);
    int fixed_children = 0;
    for (const auto& joint : link->child_joints) {
      const Placement origin = frame * to_placement(joint->parent_to_joint_origin_transform);
      switch (joint->type) {
        case urdf::Joint::FIXED: {
          ++fixed_children;
          const auto child = urdf.getLink(joint->child_link_name);
          if (!child)
            fail(path, joint->child_link_name, "joint '" + joint->name + "'", "child link not found");
          stack.emplace_back(child.get(), origin);
          break;
        }
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
          body.moving.push_back({joint.get(), origin});
          break;
        case urdf::Joint::FLOATING:
          fail(path, joint->child_link_name, "joint '" + joint->name + "' type",
               "floating joints are not supported (only revolute, continuous, prismatic, fixed)");
        case urdf::Joint::PLANAR:
          fail(path, joint->child_link_name, "joint '" + joint->name + "' type",
               "planar joints are not supported (only revolute, continuous, prismatic, fixed)");
        default:
          fail(path, joint->child_link_name, "joint '" + joint->name + "' type", "unknown joint type");
      }
    }
    if (fixed_children > 1) body.is_chain = false;
  }
  if (body.moving.size() > 1) {
    std::string names;
    for (const auto& m : body.moving) names += (names.empty() ? "'" : ", '") + m.joint->name + "'";
    fail(path, primary.name, "joint",
         "the kinematic tree branches (moving joints " + names +
             " leave this body); only serial chains are supported");
  }
  return body;
}

JointLimits joint_limits(const std::string& path, const urdf::Joint& joint) {
  JointLimits limits;
  if (!joint.limits) return limits;
  const urdf::JointLimits& l = *joint.limits;
  const std::string& link = joint.child_link_name;
  const std::string field = "joint '" + joint.name + "' limit";
  if (joint.type != urdf::Joint::CONTINUOUS) {
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.lower > l.upper) {
      fail(path, link, field,
           "lower (" + std::to_string(l.lower) + ") must not exceed upper (" + std::to_string(l.upper) + ")");
    }
    limits.lower = l.lower;
    limits.upper = l.upper;
  }
  if (!(l.velocity > 0.0)) fail(path, link, field, "velocity must be positive");
  if (!(l.effort > 0.0)) fail(path, link, field, "effort must be positive");
  limits.velocity = l.velocity;
  limits.effort = l.effort;
  return limits;
}

Model chain_from_urdf(const std::string& path, const urdf::ModelInterface& urdf) {
  const auto root = urdf.getRoot();
  if (!root) throw std::invalid_argument(path + ": URDF has no root link");

  Model model;
  model.name = urdf.getName();
  model.gravity = Vec3(0.0, 0.0, -9.81);

  Body body = collect_body(path, urdf, *root);
  for (const auto* member : body.members) link_inertia(path, *member);  // the base's links are checked too
  while (!body.moving.empty()) {
    const MovingJoint moving = body.moving.front();
    const urdf::Joint& joint = *moving.joint;
    const auto child = urdf.getLink(joint.child_link_name);
    if (!child) fail(path, joint.child_link_name, "joint '" + joint.name + "'", "child link not found");

    Link link;
    link.name = child->name;
    link.joint_name = joint.name;
    link.joint_type = joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    link.placement = moving.origin;
    const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-12) {
      fail(path, child->name, "joint '" + joint.name + "' axis", "must be a non-zero finite vector");
    }
    link.axis = axis.normalized();
    link.limits = joint_limits(path, joint);

    body = collect_body(path, urdf, *child);
    std::vector<RigidBodyInertia> parts;
    for (std::size_t k = 0; k < body.members.size(); ++k) {
      parts.push_back(expressed_in_parent(link_inertia(path, *body.members[k]), body.member_frames[k]));
    }
    link.inertia = combine(parts);
    model.links.push_back(link);

    if (body.moving.empty() && body.is_chain) model.tool = body.member_frames.back();
  }
  if (model.links.empty()) {
    throw std::invalid_argument(path + ": link '" + root->name +
                                "': joint: no revolute, continuous or prismatic joint below the root");
  }
  validate(model, path);
  return model;
}

}  // namespace

Model load_urdf(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": URDF file not found");
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::invalid_argument(path + ": cannot read the URDF file");

  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    UrdfdomMessages capture;
    urdf = urdf::parseURDF(text.str());
    messages = capture.errors();
  }
  if (!urdf || !messages.empty()) {
    throw std::invalid_argument(path + ": malformed XML or invalid URDF" +
                                (messages.empty() ? std::string() : ": " + messages));
  }
  return chain_from_urdf(path, *urdf);
}

}  // namespace ntvarm
