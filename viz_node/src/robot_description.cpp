#include "ntvarm/viz/robot_description.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ntvarm/viz/frame_transforms.hpp"

namespace ntvarm::viz {

namespace {

std::string triple(const Vec3& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Vec3 rpy(const Mat3& r) {
  const Vec3 ypr = r.eulerAngles(2, 1, 0);
  return {ypr.z(), ypr.y(), ypr.x()};
}

std::string origin(const Placement& p) {
  return "<origin xyz=\"" + triple(p.translation) + "\" rpy=\"" + triple(rpy(p.rotation)) + "\"/>";
}

std::string material(const std::string& name, const std::string& rgba) {
  return "<material name=\"" + name + "\"><color rgba=\"" + rgba + "\"/></material>";
}

// A cylinder from the frame origin to `to` (in that frame).
std::string segment(const Vec3& to, double radius, const std::string& mat) {
  const double length = to.norm();
  if (length < 1e-6) return "";
  const Eigen::Quaterniond along = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), to / length);
  Placement p{along.toRotationMatrix(), to / 2.0};
  std::ostringstream s;
  s << "<visual>" << origin(p) << "<geometry><cylinder radius=\"" << radius << "\" length=\"" << length
    << "\"/></geometry>" << mat << "</visual>";
  return s.str();
}

std::string sphere(double radius, const std::string& mat) {
  std::ostringstream s;
  s << "<visual><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><geometry><sphere radius=\"" << radius
    << "\"/></geometry>" << mat << "</visual>";
  return s.str();
}

}  // namespace

std::string robot_description_urdf(const Model& model, const DescriptionStyle& style) {
  const std::size_t n = model.dof();
  double reach = model.tool.translation.norm();
  for (const Link& l : model.links) reach += l.placement.translation.norm();
  const double radius = std::clamp(0.03 * reach, 0.005, 0.05);
  const std::string mat = material(style.prefix + "link", style.rgba);
  const std::string& pre = style.prefix;
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<robot name=\"" << model.name << "\">\n";
  u << "  <link name=\"" << pre << kBaseFrame << "\">" << sphere(1.5 * radius, mat)
    << (n > 0 ? segment(model.links[0].placement.translation, radius, mat) : "") << "</link>\n";
  for (std::size_t i = 0; i < n; ++i) {
    const Link& l = model.links[i];
    const Vec3 next = i + 1 < n ? model.links[i + 1].placement.translation : model.tool.translation;
    u << "  <link name=\"" << pre << l.name << "\">" << sphere(1.3 * radius, mat)
      << segment(next, radius, mat) << "</link>\n";
    const bool revolute = l.joint_type == JointType::Revolute;
    const bool bounded = std::isfinite(l.limits.lower) && std::isfinite(l.limits.upper);
    const char* type = !revolute ? "prismatic" : bounded ? "revolute" : "continuous";
    const std::string parent = i == 0 ? std::string(kBaseFrame) : model.links[i - 1].name;
    u << "  <joint name=\"" << pre << l.joint_name << "\" type=\"" << type << "\"><parent link=\"" << pre
      << parent << "\"/><child link=\"" << pre << l.name << "\"/>" << origin(l.placement) << "<axis xyz=\""
      << triple(l.axis) << "\"/>";
    if (!revolute || bounded) {
      u << "<limit lower=\"" << (bounded ? l.limits.lower : -1.0) << "\" upper=\""
        << (bounded ? l.limits.upper : 1.0) << "\" effort=\""
        << (std::isfinite(l.limits.effort) ? l.limits.effort : 1e6) << "\" velocity=\""
        << (std::isfinite(l.limits.velocity) ? l.limits.velocity : 1e6) << "\"/>";
    }
    u << "</joint>\n";
  }
  const std::string last = n > 0 ? model.links[n - 1].name : std::string(kBaseFrame);
  u << "  <link name=\"" << pre << "tool\">" << sphere(radius, mat) << "</link>\n";
  u << "  <joint name=\"" << pre << "tool_joint\" type=\"fixed\"><parent link=\"" << pre << last
    << "\"/><child link=\"" << pre << "tool\"/>" << origin(model.tool) << "</joint>\n";
  u << "</robot>\n";
  return u.str();
}

}  // namespace ntvarm::viz
