// Robot models compiled into the library (pure data, no files).
#pragma once

#include <string>
#include <vector>

#include "ntvarm/model/model.hpp"

namespace ntvarm {

/// Names accepted by builtin_robot().
std::vector<std::string> builtin_robot_names();

/// A built-in model by name; throws std::invalid_argument listing the known names for an unknown one.
///  - "thesis2link": the two-link planar arm of the thesis's Appendix A (point masses at the link tips,
///    l1 = 0.7 m, l2 = 0.5 m, m1 = 10 kg, m2 = 5 kg, gravity 9.8 m/s^2 along -y, joint axes along z).
///  - "puma560": the Unimation PUMA 560 (6 revolute joints), standard-DH kinematics of Corke's
///    `mdl_puma560` and the link mass properties of Armstrong, Khatib & Burdick (1986); gravity 9.81 m/s^2
///    along -z. See puma560() for the two documented departures from the published table.
/// Robots shipped as URDF files (e.g. "panda") are loaded by ntvarm_io's load_robot(), not here.
Model builtin_robot(const std::string& name);

/// The thesis's two-link arm with explicit lengths and masses (Appendix A).
Model thesis_two_link(double l1 = 0.7, double l2 = 0.5, double m1 = 10.0, double m2 = 5.0, double g = 9.8);

/// The PUMA 560 arm (see builtin_robot("puma560")); q = 0 is Corke's `qz` (the arm stretched in an L shape).
Model puma560();

}  // namespace ntvarm
