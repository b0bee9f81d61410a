#include "ntvarm/model/reduced_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ntvarm {

namespace {

// The link's frame in its parent's at joint position q (the joint transform after the fixed placement).
Placement frozen_placement(const Link& link, double q) {
  Placement joint;
  if (link.joint_type == JointType::Revolute) {
    joint.rotation = Eigen::AngleAxisd(q, link.axis).toRotationMatrix();
  } else {
    joint.translation = link.axis * q;
  }
  return link.placement * joint;
}

// Mass properties of `body`, given in a frame placed at `frame` in the target frame, added to `total`.
void add_body(RigidBodyInertia& total, const RigidBodyInertia& body, const Placement& frame) {
  const double m = total.mass + body.mass;
  if (m <= 0.0) return;
  const Vec3 com = frame.act_point(body.com);
  const Vec3 c = (total.mass * total.com + body.mass * com) / m;
  const Mat3 rotated = frame.rotation * body.inertia_com * frame.rotation.transpose();
  auto shifted = [&](double mass, const Vec3& at) {
    const Vec3 d = at - c;
    return Mat3(mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  total.inertia_com = total.inertia_com + shifted(total.mass, total.com) + rotated + shifted(body.mass, com);
  total.com = c;
  total.mass = m;
}

}  // namespace

ReducedModel lock_joints(const Model& model, const std::vector<std::pair<std::size_t, double>>& locked) {
  const std::size_t n = model.dof();
  std::vector<bool> frozen(n, false);
  std::vector<double> position(n, 0.0);
  for (const auto& [joint, q] : locked) {
    if (joint >= n) {
      throw std::invalid_argument("lock: joint index " + std::to_string(joint) +
                                  " out of range (the model has " + std::to_string(n) + " joints)");
    }
    if (frozen[joint])
      throw std::invalid_argument("lock: joint '" + model.links[joint].joint_name + "' named twice");
    if (!std::isfinite(q)) {
      throw std::invalid_argument("lock: joint '" + model.links[joint].joint_name +
                                  "': position is not finite");
    }
    frozen[joint] = true;
    position[joint] = q;
  }
  ReducedModel out;
  out.model.name = model.name;
  out.model.gravity = model.gravity;
  // anchor[i]: the reduced link that link i is welded to (-1: the base); in_anchor[i]: link i's frame in it.
  std::vector<int> anchor(n, -1);
  std::vector<Placement> in_anchor(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Link& link = model.links[i];
    const int p = model.parent(i);
    const int parent_anchor = p < 0 ? kBaseParent : anchor[static_cast<std::size_t>(p)];
    const Placement parent_in_anchor = p < 0 ? Placement::identity() : in_anchor[static_cast<std::size_t>(p)];
    if (frozen[i]) {
      anchor[i] = parent_anchor;
      in_anchor[i] = parent_in_anchor * frozen_placement(link, position[i]);
      if (parent_anchor >= 0) {
        add_body(out.model.links[static_cast<std::size_t>(parent_anchor)].inertia, link.inertia,
                 in_anchor[i]);
      }
      continue;
    }
    Link kept = link;
    kept.parent = parent_anchor;
    kept.placement = parent_in_anchor * link.placement;
    anchor[i] = static_cast<int>(out.model.links.size());
    in_anchor[i] = Placement::identity();
    out.model.links.push_back(kept);
    out.full_joint.push_back(i);
  }
  if (out.model.links.empty())
    throw std::invalid_argument("lock: every joint of '" + model.name + "' is locked");
  // The tool hangs from the full model's last link; it stays attached where that link went.
  const int last_anchor = anchor[n - 1];
  out.model.tool = last_anchor == static_cast<int>(out.model.links.size()) - 1 ? in_anchor[n - 1] * model.tool
                                                                               : Placement::identity();
  return out;
}

ReducedModel extract_chain(const Model& model, int base, std::size_t tip,
                           const std::vector<std::pair<std::size_t, double>>& held) {
  const std::size_t n = model.dof();
  if (tip >= n) throw std::invalid_argument("chain: tip link index out of range");
  if (base < kBaseParent || base >= static_cast<int>(n))
    throw std::invalid_argument("chain: base link index out of range");
  std::vector<bool> on_path(n, false);
  int a = static_cast<int>(tip);
  for (; a != base && a >= 0; a = model.parent(static_cast<std::size_t>(a)))
    on_path[static_cast<std::size_t>(a)] = true;
  if (a != base) {
    throw std::invalid_argument("chain: link '" + model.links[tip].name + "' is not below link '" +
                                model.links[static_cast<std::size_t>(base)].name + "'");
  }
  std::vector<double> position(n, 0.0);
  for (const auto& [joint, q] : held) {
    if (joint < n) position[joint] = q;
  }
  std::vector<std::pair<std::size_t, double>> locked;
  for (std::size_t i = 0; i < n; ++i) {
    if (!on_path[i]) locked.emplace_back(i, position[i]);
  }
  return lock_joints(model, locked);
}

}  // namespace ntvarm
