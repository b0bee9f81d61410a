#include "ntvarm/viz/robot_description.hpp"

#include <tinyxml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ntvarm/viz/frame_transforms.hpp"

namespace ntvarm::viz {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string triple(const Vec3& v) { return number(v.x()) + ' ' + number(v.y()) + ' ' + number(v.z()); }

// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Vec3 rpy(const Mat3& r) {
  const Vec3 ypr = r.eulerAngles(2, 1, 0);
  return {ypr.z(), ypr.y(), ypr.x()};
}

TiXmlElement element(const char* name,
                     std::initializer_list<std::pair<const char*, std::string>> attributes) {
  TiXmlElement e(name);
  for (const auto& [key, value] : attributes) e.SetAttribute(key, value);
  return e;
}

TiXmlElement origin(const Placement& p) {
  return element("origin", {{"xyz", triple(p.translation)}, {"rpy", triple(rpy(p.rotation))}});
}

// A visual: `shape` at `where`, in the description's colour.
TiXmlElement visual(const Placement& where, const TiXmlElement& shape, const TiXmlElement& material) {
  TiXmlElement v("visual");
  v.InsertEndChild(origin(where));
  TiXmlElement geometry("geometry");
  geometry.InsertEndChild(shape);
  v.InsertEndChild(geometry);
  v.InsertEndChild(material);
  return v;
}

TiXmlElement sphere(double radius, const TiXmlElement& material) {
  return visual(Placement::identity(), element("sphere", {{"radius", number(radius)}}), material);
}

// A cylinder from the frame origin to `to` (in that frame); nothing for a zero-length one.
void add_segment(TiXmlElement& link, const Vec3& to, double radius, const TiXmlElement& material) {
  const double length = to.norm();
  if (length < 1e-6) return;
  const Eigen::Quaterniond along = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), to / length);
  link.InsertEndChild(visual(Placement{along.toRotationMatrix(), to / 2.0},
                             element("cylinder", {{"radius", number(radius)}, {"length", number(length)}}),
                             material));
}

}  // namespace

std::string robot_description_urdf(const Model& model, const DescriptionStyle& style) {
  const std::size_t n = model.dof();
  double reach = model.tool.translation.norm();
  for (const Link& l : model.links) reach += l.placement.translation.norm();
  const double radius = std::clamp(0.03 * reach, 0.005, 0.05);
  const std::string& pre = style.prefix;
  TiXmlElement material = element("material", {{"name", pre + "link"}});
  material.InsertEndChild(element("color", {{"rgba", style.rgba}}));

  TiXmlElement robot = element("robot", {{"name", model.name}});
  TiXmlElement base = element("link", {{"name", pre + kBaseFrame}});
  base.InsertEndChild(sphere(1.5 * radius, material));
  if (n > 0) add_segment(base, model.links[0].placement.translation, radius, material);
  robot.InsertEndChild(base);
  for (std::size_t i = 0; i < n; ++i) {
    const Link& l = model.links[i];
    const Vec3 next = i + 1 < n ? model.links[i + 1].placement.translation : model.tool.translation;
    TiXmlElement link = element("link", {{"name", pre + l.name}});
    link.InsertEndChild(sphere(1.3 * radius, material));
    add_segment(link, next, radius, material);
    robot.InsertEndChild(link);

    const bool revolute = l.joint_type == JointType::Revolute;
    const bool bounded = std::isfinite(l.limits.lower) && std::isfinite(l.limits.upper);
    const char* type = !revolute ? "prismatic" : bounded ? "revolute" : "continuous";
    const std::string parent = i == 0 ? std::string(kBaseFrame) : model.links[i - 1].name;
    TiXmlElement joint = element("joint", {{"name", pre + l.joint_name}, {"type", type}});
    joint.InsertEndChild(element("parent", {{"link", pre + parent}}));
    joint.InsertEndChild(element("child", {{"link", pre + l.name}}));
    joint.InsertEndChild(origin(l.placement));
    joint.InsertEndChild(element("axis", {{"xyz", triple(l.axis)}}));
    if (!revolute || bounded) {
      // URDF requires limits on prismatic and revolute joints; unbounded ones get a nominal range.
      joint.InsertEndChild(element(
          "limit", {{"lower", number(bounded ? l.limits.lower : -1.0)},
                    {"upper", number(bounded ? l.limits.upper : 1.0)},
                    {"effort", number(std::isfinite(l.limits.effort) ? l.limits.effort : 1e6)},
                    {"velocity", number(std::isfinite(l.limits.velocity) ? l.limits.velocity : 1e6)}}));
    }
    robot.InsertEndChild(joint);
  }
  TiXmlElement tool = element("link", {{"name", pre + "tool"}});
  tool.InsertEndChild(sphere(radius, material));
  robot.InsertEndChild(tool);
  const std::string last = n > 0 ? model.links[n - 1].name : std::string(kBaseFrame);
  TiXmlElement tool_joint = element("joint", {{"name", pre + "tool_joint"}, {"type", "fixed"}});
  tool_joint.InsertEndChild(element("parent", {{"link", pre + last}}));
  tool_joint.InsertEndChild(element("child", {{"link", pre + "tool"}}));
  tool_joint.InsertEndChild(origin(model.tool));
  robot.InsertEndChild(tool_joint);

  TiXmlDocument doc;
  doc.InsertEndChild(TiXmlDeclaration("1.0", "", ""));
  doc.InsertEndChild(robot);
  TiXmlPrinter printer;
  printer.SetIndent("  ");
  doc.Accept(&printer);
  return printer.Str();
}

}  // namespace ntvarm::viz
