// A URDF of the arm with simple geometry (a sphere at each joint, a cylinder from each joint to the next
// and to the tool), made from the Model, for Foxglove's 3D panel: its link names are the frames
// FrameTransformer publishes (with the same prefix), so the panel draws the arm where the transforms put it.
#pragma once

#include <string>

#include "ntvarm/model/model.hpp"

namespace ntvarm::viz {

struct DescriptionStyle {
  std::string prefix;                  // prepended to every link and joint name
  std::string rgba = "0.2 0.5 0.9 1";  // colour of the links
};

std::string robot_description_urdf(const Model& model, const DescriptionStyle& style);

}  // namespace ntvarm::viz
