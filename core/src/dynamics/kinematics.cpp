#include "joint_step.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"

namespace ntvarm {

namespace detail {

void joint_placements(const Model& model, Data& data, const VectorRef& q) {
  check_size(model, q, "q");
  joint_sin_cos(model, data, q);
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Link& link = model.links[i];
    joint_placement(link, joint_kind(link), q(ii), data.joint_sin(ii), data.joint_cos(ii),
                    data.parent_to_link[i]);
    data.joint_motion[i] = joint_motion_subspace(link);
  }
}

}  // namespace detail

void forward_kinematics(const Model& model, Data& data, const VectorRef& q) {
  detail::joint_placements(model, data, q);
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const int p = model.parent(i);
    data.base_to_link[i] = p < 0 ? data.parent_to_link[i]
                                 : data.base_to_link[static_cast<std::size_t>(p)] * data.parent_to_link[i];
    data.world_motion[i] = data.base_to_link[i].act_motion(data.joint_motion[i]);
  }
}

}  // namespace ntvarm
