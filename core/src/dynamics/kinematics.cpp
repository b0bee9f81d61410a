#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

void forward_kinematics(const Model& model, Data& data, const VectorRef& q) {
  detail::check_size(model, q, "q");
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Link& link = model.links[i];
    const auto ii = static_cast<Eigen::Index>(i);
    Placement joint;
    Vec6 s = Vec6::Zero();
    if (link.joint_type == JointType::Revolute) {
      joint.rotation = Eigen::AngleAxisd(q(ii), link.axis).toRotationMatrix();
      s.head<3>() = link.axis;
    } else {
      joint.translation = link.axis * q(ii);
      s.tail<3>() = link.axis;
    }
    data.joint_motion[i] = s;
    data.parent_to_link[i] = link.placement * joint;
    data.base_to_link[i] =
        i == 0 ? data.parent_to_link[i] : data.base_to_link[i - 1] * data.parent_to_link[i];
    data.world_motion[i] = data.base_to_link[i].act_motion(s);
  }
}

}  // namespace ntvarm
