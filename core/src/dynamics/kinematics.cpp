#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace detail {

void joint_placements(const Model& model, Data& data, const VectorRef& q) {
  check_size(model, q, "q");
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Link& link = model.links[i];
    const double qi = q(static_cast<Eigen::Index>(i));
    Vec6 s = Vec6::Zero();
    Placement& x = data.parent_to_link[i];
    if (link.joint_type == JointType::Revolute) {
      // Rodrigues' formula directly: cheaper than going through Eigen::AngleAxis on the hot path.
      const double c = std::cos(qi), sn = std::sin(qi);
      const Vec3& a = link.axis;
      Mat3 r = (1.0 - c) * (a * a.transpose());
      r.diagonal().array() += c;
      r(0, 1) -= sn * a.z();
      r(1, 0) += sn * a.z();
      r(0, 2) += sn * a.y();
      r(2, 0) -= sn * a.y();
      r(1, 2) -= sn * a.x();
      r(2, 1) += sn * a.x();
      x.rotation.noalias() = link.placement.rotation * r;
      x.translation = link.placement.translation;
      s.head<3>() = a;
    } else {
      x.rotation = link.placement.rotation;
      x.translation = link.placement.translation + link.placement.rotation * (link.axis * qi);
      s.tail<3>() = link.axis;
    }
    data.joint_motion[i] = s;
  }
}

}  // namespace detail

void forward_kinematics(const Model& model, Data& data, const VectorRef& q) {
  detail::joint_placements(model, data, q);
  for (std::size_t i = 0; i < model.dof(); ++i) {
    data.base_to_link[i] = i == 0 ? data.parent_to_link[i] : data.base_to_link[i - 1] * data.parent_to_link[i];
    data.world_motion[i] = data.base_to_link[i].act_motion(data.joint_motion[i]);
  }
}

}  // namespace ntvarm
