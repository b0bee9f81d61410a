#include "ntvarm/io/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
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

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Mass properties of one URDF link in its own frame (all zero for a frame without an inertial). Refuses a
// negative or non-finite mass and a negative principal moment (no body has them); an inertia that breaks
// the triangle inequality is reported to `warnings` (refused under strict).
RigidBodyInertia link_inertia(const std::string& path, const urdf::Link& link, bool strict,
                              std::vector<std::string>& warnings) {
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
    fail(path, link.name, "mass", "must be positive and finite, got " + number(in.mass));
  }
  if (!inertia.allFinite() || !body.com.allFinite()) fail(path, link.name, "inertia", "not finite");
  if (in.mass == 0.0) return body;  // a frame; refused below if it is a moving body with no other mass
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia, Eigen::EigenvaluesOnly);
  const Vec3 ev = eig.eigenvalues();
  if (ev(0) < -1e-12 * std::max(1.0, ev.cwiseAbs().maxCoeff())) {
    fail(path, link.name, "inertia", "a principal moment is negative (" + number(ev(0)) + " kg m^2)");
  }
  const double violation = triangle_violation(body);
  if (violation > 1e-9 * std::max(1.0, ev(2))) {
    const std::string what =
        "principal moments violate the triangle inequality: I3 - I1 - I2 = " + number(violation) +
        " kg m^2 (" + number(100.0 * violation / ev(2)) + " % of I3)";
    if (strict) fail(path, link.name, "inertia", what + "; refused under strict");
    warnings.push_back("link '" + link.name + "': inertia: " + what);
  }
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

JointLimits joint_limits(const std::string& path, const urdf::Joint& joint, std::vector<std::string>& notes) {
  JointLimits limits;
  if (!joint.limits) return limits;
  const urdf::JointLimits& l = *joint.limits;
  const std::string& link = joint.child_link_name;
  const std::string field = "joint '" + joint.name + "' limit";
  if (joint.type != urdf::Joint::CONTINUOUS) {
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.lower > l.upper) {
      fail(path, link, field,
           "lower (" + number(l.lower) + ") must not exceed upper (" + number(l.upper) + ")");
    }
    limits.lower = l.lower;
    limits.upper = l.upper;
  }
  if (!std::isfinite(l.velocity) || l.velocity < 0.0)
    fail(path, link, field, "velocity must not be negative");
  if (!std::isfinite(l.effort) || l.effort < 0.0) fail(path, link, field, "effort must not be negative");
  // effort="0" / velocity="0" is how many files say "not stated".
  if (l.effort > 0.0) {
    limits.effort = l.effort;
  } else {
    notes.push_back("joint '" + joint.name +
                    "': effort 0 taken as no limit from the file (the scenario's torque_limit applies)");
  }
  if (l.velocity > 0.0) {
    limits.velocity = l.velocity;
  } else {
    notes.push_back("joint '" + joint.name + "': velocity 0 taken as no limit from the file");
  }
  return limits;
}

bool moving(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
         joint.type == urdf::Joint::PRISMATIC;
}

// Structure checks on the whole file before anything walks it: each link the child of at most one joint
// (a second parent closes a cycle, which a walk from the root would follow for ever) and the joint count
// within the bound.
void check_structure(const std::string& path, const urdf::ModelInterface& urdf, const UrdfOptions& options) {
  std::map<std::string, std::string> parent_joint;
  std::size_t moving_joints = 0;
  for (const auto& [name, joint] : urdf.joints_) {
    if (!joint) continue;
    if (moving(*joint)) ++moving_joints;
    const auto [it, fresh] = parent_joint.emplace(joint->child_link_name, name);
    if (!fresh) {
      fail(path, joint->child_link_name, "joint",
           "is the child of two joints ('" + it->second + "' and '" + name +
               "'): the links form a cycle or a link has two parents; a URDF must be a tree");
    }
    if (joint->child_link_name == joint->parent_link_name) {
      fail(path, joint->child_link_name, "joint '" + name + "'", "joins the link to itself (a cycle)");
    }
  }
  if (moving_joints > options.max_joints) {
    throw std::invalid_argument(path + ": " + std::to_string(moving_joints) +
                                " moving joints, more than the " + std::to_string(options.max_joints) +
                                " a robot may have");
  }
}

// A depth-first walk from the root: the stack holds the URDF links still to visit with the model link they
// belong to; a moving joint's child starts a new model link when it is taken off the stack, so links are
// numbered in preorder and each parent comes before its children.
UrdfRobot tree_from_urdf(const std::string& path, const urdf::ModelInterface& urdf,
                         const UrdfOptions& options) {
  const auto root = urdf.getRoot();
  if (!root) throw std::invalid_argument(path + ": URDF has no root link");
  check_structure(path, urdf, options);

  UrdfRobot out;
  out.root = root->name;
  Model& model = out.model;
  model.name = urdf.getName();
  model.gravity = Vec3(0.0, 0.0, -9.81);

  struct Pending {
    const urdf::Link* link;
    const urdf::Joint* joint;  // the moving joint into link (nullptr: welded to `owner`)
    int owner;                 // model link (or kBaseParent) this link is welded to or hangs from
    Placement frame;           // link frame (for a moving joint: the joint frame) in the owner's frame
  };
  std::vector<Pending> stack = {{root.get(), nullptr, kBaseParent, Placement::identity()}};
  std::vector<std::vector<RigidBodyInertia>> parts;
  std::set<std::string> visited;
  while (!stack.empty()) {
    Pending item = stack.back();
    stack.pop_back();
    const urdf::Link& link = *item.link;
    if (!visited.insert(link.name).second) {
      fail(path, link.name, "joint", "reached twice from the root (a cycle)");
    }
    int owner = item.owner;
    Placement frame = item.frame;
    if (item.joint) {
      const urdf::Joint& joint = *item.joint;
      Link l;
      l.name = link.name;
      l.joint_name = joint.name;
      l.joint_type = joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
      l.parent = item.owner;
      l.placement = item.frame;
      const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-12) {
        fail(path, link.name, "joint '" + joint.name + "' axis", "must be a non-zero finite vector");
      }
      l.axis = axis.normalized();
      l.limits = joint_limits(path, joint, out.notes);
      if (joint.mimic) out.mimic.push_back({joint.name, joint.mimic->joint_name});
      owner = static_cast<int>(model.links.size());
      model.links.push_back(l);
      parts.emplace_back();
      frame = Placement::identity();
    }
    out.frames.push_back({link.name, owner, frame});
    const RigidBodyInertia body = link_inertia(path, link, options.strict, out.warnings);
    if (owner >= 0) {
      parts[static_cast<std::size_t>(owner)].push_back(expressed_in_parent(body, frame));
    } else if (link.inertial && (body.mass != 0.0 || body.inertia_com.norm() != 0.0)) {
      out.notes.push_back("link '" + link.name +
                          "': inertial ignored (it is part of the fixed base, which does not move)");
    }
    // Children pushed in reverse so that they are visited in urdfdom's order.
    for (auto it = link.child_joints.rbegin(); it != link.child_joints.rend(); ++it) {
      const urdf::Joint& joint = **it;
      const auto child = urdf.getLink(joint.child_link_name);
      if (!child) fail(path, joint.child_link_name, "joint '" + joint.name + "'", "child link not found");
      const Placement origin = frame * to_placement(joint.parent_to_joint_origin_transform);
      switch (joint.type) {
        case urdf::Joint::FIXED:
          stack.push_back({child.get(), nullptr, owner, origin});
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
          stack.push_back({child.get(), &joint, owner, origin});
          break;
        case urdf::Joint::FLOATING:
          fail(path, joint.child_link_name, "joint '" + joint.name + "' type",
               "floating joints are not supported (only revolute, continuous, prismatic, fixed)");
        case urdf::Joint::PLANAR:
          fail(path, joint.child_link_name, "joint '" + joint.name + "' type",
               "planar joints are not supported (only revolute, continuous, prismatic, fixed)");
        default:
          fail(path, joint.child_link_name, "joint '" + joint.name + "' type", "unknown joint type");
      }
    }
  }
  if (model.links.empty()) {
    throw std::invalid_argument(path + ": link '" + root->name +
                                "': joint: no revolute, continuous or prismatic joint below the root");
  }
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    model.links[i].inertia = combine(parts[i]);
    if (model.links[i].inertia.mass <= 0.0) {
      fail(path, model.links[i].name, "mass",
           "the body moved by joint '" + model.links[i].joint_name +
               "' has zero mass (with nothing to move, its joint has no inertia)");
    }
  }
  // Fixed frames welded to the last link give the tool when they form a single chain (the deepest frame).
  const int last = static_cast<int>(model.links.size()) - 1;
  int welded = 0;
  for (const UrdfFrame& f : out.frames) {
    if (f.model_link == last) {
      ++welded;
      model.tool = f.frame;
    }
  }
  bool single_chain = true;
  for (const UrdfFrame& f : out.frames) {
    if (f.model_link != last) continue;
    const auto l = urdf.getLink(f.name);
    int fixed_children = 0;
    for (const auto& j : l->child_joints) fixed_children += j->type == urdf::Joint::FIXED ? 1 : 0;
    if (fixed_children > 1) single_chain = false;
  }
  if (!single_chain || welded == 0) model.tool = Placement::identity();
  validate(model, path, /*allow_triangle_violation=*/!options.strict);
  return out;
}

}  // namespace

UrdfRobot read_urdf(const std::string& path, const UrdfOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": URDF file not found");
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::invalid_argument(path + ": cannot read the URDF file");

  return read_urdf_text(text.str(), path, options);
}

namespace {

// True when `text` is well-formed UTF-8 without NUL bytes. TinyXML (under urdfdom) steps over a multi-byte
// sequence by the length its lead byte announces, so a truncated sequence at the end makes it read past the
// terminating NUL (a heap overflow the URDF fuzzer found); a URDF is XML text, so anything else is refused.
bool is_utf8_text(const std::string& text) {
  const std::size_t size = text.size();
  for (std::size_t i = 0; i < size;) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t n = 0;  // continuation bytes the lead byte announces
    if (c == 0) return false;
    if (c < 0x80) {
      n = 0;
    } else if ((c >> 5) == 0x6) {
      n = 1;
    } else if ((c >> 4) == 0xE) {
      n = 2;
    } else if ((c >> 3) == 0x1E) {
      n = 3;
    } else {
      return false;
    }
    if (n > size - i - 1) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return false;
    }
    i += n + 1;
  }
  return true;
}

}  // namespace

UrdfRobot read_urdf_text(const std::string& text, const std::string& path, const UrdfOptions& options) {
  if (!is_utf8_text(text)) {
    throw std::invalid_argument(path + ": not a URDF: the file is not UTF-8 text (or holds NUL bytes)");
  }
  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    UrdfdomMessages capture;
    urdf = urdf::parseURDF(text);
    messages = capture.errors();
  }
  // urdfdom links hold their children by shared_ptr, so a file whose links form a cycle would never be
  // freed: cut those references when done, whatever the outcome.
  struct CutChildLinks {
    urdf::ModelInterfaceSharedPtr model;
    ~CutChildLinks() {
      if (!model) return;
      for (auto& entry : model->links_) {
        if (entry.second) entry.second->child_links.clear();
      }
    }
  } cut{urdf};
  if (!urdf || !messages.empty()) {
    throw std::invalid_argument(path + ": malformed XML or invalid URDF" +
                                (messages.empty() ? std::string() : ": " + messages));
  }
  return tree_from_urdf(path, *urdf, options);
}

Model load_urdf(const std::string& path) {
  UrdfRobot robot = read_urdf(path);
  if (!robot.mimic.empty()) {
    const UrdfMimic& m = robot.mimic.front();
    throw std::invalid_argument(path + ": joint '" + m.joint + "' mimics joint '" + m.follows +
                                "': mimic joints are not supported (lock it: lock: {" + m.joint +
                                ": VALUE})");
  }
  return std::move(robot.model);
}

}  // namespace ntvarm
