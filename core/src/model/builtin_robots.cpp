#include "ntvarm/model/builtin_robots.hpp"

#include <numbers>
#include <stdexcept>

namespace ntvarm {

Model thesis_two_link(double l1, double l2, double m1, double m2, double g) {
  Model model;
  model.name = "thesis2link";
  model.gravity = Vec3(0.0, -g, 0.0);

  // Joint frames sit at the shoulder and at the elbow; q = 0 points along +x, positive counter-clockwise
  // about +z. Each link is a point mass at its tip (Appendix A).
  Link upper;
  upper.name = "link1";
  upper.joint_name = "shoulder";
  upper.inertia.mass = m1;
  upper.inertia.com = Vec3(l1, 0.0, 0.0);
  upper.limits.effort = 1e4;

  Link fore;
  fore.name = "link2";
  fore.joint_name = "elbow";
  fore.placement.translation = Vec3(l1, 0.0, 0.0);
  fore.inertia.mass = m2;
  fore.inertia.com = Vec3(l2, 0.0, 0.0);
  fore.limits.effort = 1e4;

  model.links = {upper, fore};
  model.tool.translation = Vec3(l2, 0.0, 0.0);
  return model;
}

namespace {

// One row of a standard (distal) Denavit-Hartenberg table plus the link's mass properties expressed in the
// DH frame i at the distal end of link i, as Corke's Robotics Toolbox gives them.
struct DistalDhLink {
  double d, a, alpha;
  double mass;
  Vec3 com;        // r: centre of mass in DH frame i
  Vec3 principal;  // Ixx, Iyy, Izz about the centre of mass, DH frame i axes (all products are zero)
  double lower_deg, upper_deg;
};

// Tz(d) Tx(a) Rx(alpha): DH frame i in the frame that rotates with joint i.
Placement dh_offset(const DistalDhLink& l) {
  Placement p;
  p.rotation = Eigen::AngleAxisd(l.alpha, Vec3::UnitX()).toRotationMatrix();
  p.translation = Vec3(l.a, 0.0, l.d);
  return p;
}

// Our link frame i is DH frame i-1 turned by q_i about its z axis, so joint i's axis is the link's z and the
// constant part of the DH transform, Tz(d) Tx(a) Rx(alpha), becomes the next link's placement. Mass
// properties given in the distal DH frame i are carried back through that same constant transform.
Model from_distal_dh(const std::string& name, const std::vector<DistalDhLink>& table) {
  Model model;
  model.name = name;
  model.gravity = Vec3(0.0, 0.0, -9.81);
  constexpr double kDeg = std::numbers::pi / 180.0;
  Placement previous_offset = Placement::identity();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const DistalDhLink& row = table[i];
    const Placement offset = dh_offset(row);
    Link link;
    link.name = "link" + std::to_string(i + 1);
    link.joint_name = "joint" + std::to_string(i + 1);
    link.placement = previous_offset;
    link.inertia.mass = row.mass;
    link.inertia.com = offset.act_point(row.com);
    link.inertia.inertia_com = offset.rotation * row.principal.asDiagonal() * offset.rotation.transpose();
    link.limits.lower = row.lower_deg * kDeg;
    link.limits.upper = row.upper_deg * kDeg;
    model.links.push_back(link);
    previous_offset = offset;
  }
  model.tool = previous_offset;
  return model;
}

}  // namespace

// Kinematics: standard DH of Corke's Robotics Toolbox `mdl_puma560` (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005,
// d4 = 0.4318; joint limits from Wang & Chen, IEEE T-RA 7(4) 1991, as quoted there). Mass properties:
// B. Armstrong, O. Khatib, J. Burdick, "The Explicit Dynamic Model and Inertial Parameters of the PUMA 560
// Arm", ICRA 1986, in the standard-DH frames of `mdl_puma560` (P. Corke, B. Armstrong-Helouvry, "A search for
// consensus among model parameters reported for the PUMA 560 robot", ICRA 1994). Motor armature inertia,
// gear ratios and friction are not part of this rigid-body model. Two deliberate departures:
//  - Link 1: Armstrong et al. report no mass (Corke uses m1 = 0) and only the moment about the joint axis,
//    0.35 kg m^2. A zero mass is not a physical body, so m1 = 1 kg is ASSUMED, with the centre of mass on the
//    axis and transverse moments equal to 0.35 (an isotropic body, strictly inside the triangle inequality).
//    None of these three choices changes any joint torque: link 1 only ever rotates about the fixed
//    z axis, so only its axial moment enters the dynamics.
//  - Link 3: `mdl_puma560` lists (Ixx, Iyy, Izz) = (0.066, 0.086, 0.0125), which violates the triangle
//    inequality (0.066 + 0.0125 < 0.086) and so is not the inertia of any body. Armstrong et al.'s value, as
//    in Corke's `mdl_puma560akb` (modified DH, y and z swapped relative to the standard frame), is
//    (0.066, 0.066, 0.0125) in the standard frame; that is used here.
Model puma560() {
  const double half_pi = std::numbers::pi / 2.0;
  const std::vector<DistalDhLink> table = {
      {0.0, 0.0, half_pi, 1.0, Vec3(0.0, 0.0, 0.0), Vec3(0.35, 0.35, 0.35), -160.0, 160.0},
      {0.0, 0.4318, 0.0, 17.4, Vec3(-0.3638, 0.006, 0.2275), Vec3(0.13, 0.524, 0.539), -45.0, 225.0},
      {0.15005, 0.0203, -half_pi, 4.8, Vec3(-0.0203, -0.0141, 0.070), Vec3(0.066, 0.066, 0.0125), -225.0,
       45.0},
      {0.4318, 0.0, half_pi, 0.82, Vec3(0.0, 0.019, 0.0), Vec3(1.8e-3, 1.3e-3, 1.8e-3), -110.0, 170.0},
      {0.0, 0.0, -half_pi, 0.34, Vec3(0.0, 0.0, 0.0), Vec3(0.3e-3, 0.4e-3, 0.3e-3), -100.0, 100.0},
      {0.0, 0.0, 0.0, 0.09, Vec3(0.0, 0.0, 0.032), Vec3(0.15e-3, 0.15e-3, 0.04e-3), -266.0, 266.0},
  };
  return from_distal_dh("puma560", table);
}

std::vector<std::string> builtin_robot_names() { return {"thesis2link", "puma560"}; }

Model builtin_robot(const std::string& name) {
  if (name == "thesis2link") return thesis_two_link();
  if (name == "puma560") return puma560();
  std::string known;
  for (const auto& n : builtin_robot_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown built-in robot '" + name + "' (known: " + known + ")");
}

}  // namespace ntvarm
