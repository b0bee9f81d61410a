// Robot models: the built-in models, the shipped URDF robots and the URDF loader (ntvarm_io).
// Kinematics is checked by composing placements here, so these tests do not depend on the dynamics code.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "ntvarm/io/robots.hpp"
#include "ntvarm/io/urdf.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {
namespace {

constexpr double kPi = std::numbers::pi;

// Compositions of at most ~8 rigid transforms of O(1) numbers: rounding error is a few ulps per product,
// ~1e-15 per step, so 1e-12 leaves three orders of margin and still catches any wrong offset or sign.
constexpr double kKinematicTol = 1e-12;

Mat3 axis_rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// Pose of every link frame in the base frame (index i = link i), then the tool.
std::vector<Placement> link_poses(const Model& model, const Eigen::VectorXd& q) {
  std::vector<Placement> poses;
  Placement pose;
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Link& link = model.links[i];
    Placement joint;
    if (link.joint_type == JointType::Revolute) {
      joint.rotation = axis_rotation(link.axis, q(static_cast<Eigen::Index>(i)));
    } else {
      joint.translation = link.axis * q(static_cast<Eigen::Index>(i));
    }
    pose = pose * link.placement * joint;
    poses.push_back(pose);
  }
  poses.push_back(pose * model.tool);
  return poses;
}

// URDF's rpy convention: fixed-axis roll about x, then pitch about y, then yaw about z.
Mat3 rpy(double roll, double pitch, double yaw) {
  return axis_rotation(Vec3::UnitZ(), yaw) * axis_rotation(Vec3::UnitY(), pitch) *
         axis_rotation(Vec3::UnitX(), roll);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  for (const auto& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "message \"" << message << "\" lacks \"" << part << "\"";
  }
}

// A temporary directory for URDF files written by a test, removed afterwards.
class UrdfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ntvarm_robot_models_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& body) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << "<?xml version=\"1.0\"?>\n<robot name=\"test\">\n" << body << "\n</robot>\n";
    return path;
  }

  std::filesystem::path dir_;
};

std::string inertial(const std::string& mass, const std::string& diag = "0.01 0.01 0.01",
                     const std::string& xyz = "0 0 0", const std::string& rpy_text = "0 0 0") {
  std::istringstream d(diag);
  std::string ixx, iyy, izz;
  d >> ixx >> iyy >> izz;
  return "<inertial><origin xyz=\"" + xyz + "\" rpy=\"" + rpy_text + "\"/><mass value=\"" + mass +
         "\"/><inertia ixx=\"" + ixx + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + iyy + "\" iyz=\"0\" izz=\"" + izz +
         "\"/></inertial>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + extra + "</joint>";
}

const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" velocity=\"2\" effort=\"10\"/>";

// ---------------------------------------------------------------------------------------------------------

TEST(RobotModels, EveryNamedRobotLoadsAndValidates) {
  for (const auto& name : robot_names()) {
    SCOPED_TRACE(name);
    const Model model = load_robot(name);
    EXPECT_NO_THROW(validate(model, name));
    EXPECT_GT(model.dof(), 0u);
    EXPECT_EQ(model.name, name);
  }
  EXPECT_EQ(load_robot("thesis2link").dof(), 2u);
  EXPECT_EQ(load_robot("puma560").dof(), 6u);
  EXPECT_EQ(load_robot("panda").dof(), 7u);
}

TEST(RobotModels, UnknownRobotNameListsTheKnownOnes) {
  const std::string message = error_of([] { load_robot("no_such_robot"); });
  expect_mentions(message, {"no_such_robot", "thesis2link", "puma560", "panda"});
  expect_mentions(error_of([] { builtin_robot("panda"); }), {"panda", "puma560"});
}

// The PUMA model must reproduce Corke's standard-DH chain T = prod Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
// with each link's centre of mass r_i and inertia given in DH frame i (Corke's mdl_puma560, the link-3
// inertia as in Armstrong et al.; see builtin_robots.cpp), at arbitrary joint angles.
TEST(RobotModels, Puma560ReproducesTheStandardDhModel) {
  struct Row {
    double d, a, alpha, mass;
    Vec3 r, principal;
  };
  const std::vector<Row> dh = {
      {0.0, 0.0, kPi / 2, 1.0, Vec3(0, 0, 0), Vec3(0.35, 0.35, 0.35)},
      {0.0, 0.4318, 0.0, 17.4, Vec3(-0.3638, 0.006, 0.2275), Vec3(0.13, 0.524, 0.539)},
      {0.15005, 0.0203, -kPi / 2, 4.8, Vec3(-0.0203, -0.0141, 0.070), Vec3(0.066, 0.066, 0.0125)},
      {0.4318, 0.0, kPi / 2, 0.82, Vec3(0, 0.019, 0), Vec3(1.8e-3, 1.3e-3, 1.8e-3)},
      {0.0, 0.0, -kPi / 2, 0.34, Vec3(0, 0, 0), Vec3(0.3e-3, 0.4e-3, 0.3e-3)},
      {0.0, 0.0, 0.0, 0.09, Vec3(0, 0, 0.032), Vec3(0.15e-3, 0.15e-3, 0.04e-3)},
  };
  const Model model = builtin_robot("puma560");
  ASSERT_EQ(model.dof(), 6u);
  EXPECT_EQ(model.gravity, Vec3(0, 0, -9.81));

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    if (trial > 0) {
      for (int i = 0; i < 6; ++i) q(i) = angle(rng);
    }
    const std::vector<Placement> poses = link_poses(model, q);
    Placement frame;  // DH frame i
    for (int i = 0; i < 6; ++i) {
      Placement step;
      step.rotation = axis_rotation(Vec3::UnitZ(), q(i)) * axis_rotation(Vec3::UnitX(), dh[i].alpha);
      step.translation = axis_rotation(Vec3::UnitZ(), q(i)) * Vec3(dh[i].a, 0, dh[i].d);
      frame = frame * step;
      const Link& link = model.links[i];
      const Vec3 com_dh = frame.act_point(dh[i].r);
      const Vec3 com_model = poses[i].act_point(link.inertia.com);
      EXPECT_LT((com_dh - com_model).norm(), kKinematicTol) << "link " << i << " trial " << trial;
      const Mat3 inertia_dh = frame.rotation * dh[i].principal.asDiagonal() * frame.rotation.transpose();
      const Mat3 inertia_model = poses[i].rotation * link.inertia.inertia_com * poses[i].rotation.transpose();
      EXPECT_LT((inertia_dh - inertia_model).norm(), kKinematicTol) << "link " << i;
      EXPECT_DOUBLE_EQ(link.inertia.mass, dh[i].mass);
    }
    EXPECT_LT((poses.back().translation - frame.translation).norm(), kKinematicTol)
        << "tool, trial " << trial;
    EXPECT_LT((poses.back().rotation - frame.rotation).norm(), kKinematicTol) << "tool, trial " << trial;
    if (trial == 0) {
      // Corke's qz pose: the wrist centre is at (a2 + a3, -d3, d4) with the identity orientation.
      EXPECT_LT((poses.back().translation - Vec3(0.4318 + 0.0203, -0.15005, 0.4318)).norm(), kKinematicTol);
      EXPECT_LT((poses.back().rotation - Mat3::Identity()).norm(), kKinematicTol);
    }
  }
  // Link 1's only dynamically visible parameter: the moment about the joint axis (Armstrong et al.).
  EXPECT_NEAR(model.links[0].inertia.inertia_origin()(2, 2), 0.35, 1e-15);
}

TEST(RobotModels, PandaUrdfHasThePublishedMassesAndKinematics) {
  const Model model = load_robot("panda");
  ASSERT_EQ(model.dof(), 7u);
  EXPECT_EQ(model.gravity, Vec3(0, 0, -9.81));
  // Gaz et al., RA-L 2019, supplementary Table VIII (link masses, kg).
  const double masses[7] = {4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522};
  double total = 0.0;
  for (int i = 0; i < 7; ++i) {
    const Link& link = model.links[i];
    EXPECT_EQ(link.name, "panda_link" + std::to_string(i + 1));
    EXPECT_EQ(link.joint_name, "panda_joint" + std::to_string(i + 1));
    EXPECT_EQ(link.joint_type, JointType::Revolute);
    EXPECT_DOUBLE_EQ(link.inertia.mass, masses[i]);
    total += link.inertia.mass;
  }
  EXPECT_NEAR(total, 16.062132, 1e-12);
  // A few published figures read back: link 4 centre of mass and Ixy (Table IX), joint limits.
  EXPECT_LT((model.links[3].inertia.com - Vec3(-5.317e-02, 1.04419e-01, 2.7454e-02)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(model.links[3].inertia.inertia_com(0, 1), 7.7960e-03);
  EXPECT_DOUBLE_EQ(model.links[3].limits.upper, -0.0698);
  EXPECT_DOUBLE_EQ(model.links[0].limits.effort, 87.0);
  EXPECT_DOUBLE_EQ(model.links[6].limits.effort, 12.0);
  EXPECT_DOUBLE_EQ(model.links[6].limits.velocity, 2.61);

  // At q = 0 the flange is at x = a7 = 0.088, z = d1 + d3 + d5 - d_flange = 0.926, pointing down.
  const std::vector<Placement> poses = link_poses(model, Eigen::VectorXd::Zero(7));
  EXPECT_LT((poses.back().translation - Vec3(0.088, 0.0, 0.926)).norm(), kKinematicTol);
  EXPECT_LT((poses.back().rotation - Vec3(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), kKinematicTol);
}

// inertia_from_parameters must invert inertial_parameters for every link of every robot. The conversion
// adds and subtracts m |c|^2 terms, so the round-off is ~eps (|I_c| + m |c|^2); 1e-12 of that is generous.
TEST(RobotModels, InertialParametersRoundTrip) {
  for (const auto& name : robot_names()) {
    SCOPED_TRACE(name);
    const Model model = load_robot(name);
    for (const Link& link : model.links) {
      const RigidBodyInertia& in = link.inertia;
      const double scale = 1.0 + in.inertia_com.norm() + in.mass * in.com.squaredNorm();
      const Eigen::Matrix<double, 10, 1> p = inertial_parameters(in);
      EXPECT_DOUBLE_EQ(p(0), in.mass);
      EXPECT_LT((p.segment<3>(1) - in.mass * in.com).norm(), 1e-12 * scale);
      const RigidBodyInertia back = inertia_from_parameters(p);
      EXPECT_NEAR(back.mass, in.mass, 1e-15 * in.mass);
      EXPECT_LT((back.com - in.com).norm(), 1e-12 * (1.0 + in.com.norm()));
      EXPECT_LT((back.inertia_com - in.inertia_com).norm(), 1e-12 * scale);
    }
    const Eigen::VectorXd stacked = inertial_parameters(model);
    ASSERT_EQ(stacked.size(), 10 * static_cast<Eigen::Index>(model.dof()));
    const Model rebuilt = with_inertial_parameters(model, stacked);
    EXPECT_LT((inertial_parameters(rebuilt) - stacked).norm(), 1e-12 * (1.0 + stacked.norm()));
    EXPECT_NO_THROW(validate(rebuilt, name));
  }
}

// The thesis's arm written as a URDF (continuous joints, point masses at the tips, a fixed tool frame)
// gives the built-in model link for link. Only gravity differs: a URDF carries none and ntvarm's URDF
// convention is -z, while the thesis's vertical plane puts it along -y; the velocity limit is finite in a
// URDF.
TEST_F(UrdfFiles, ThesisTwoLinkUrdfMatchesTheBuiltIn) {
  const std::string limit = "<limit effort=\"10000\" velocity=\"1000\"/><axis xyz=\"0 0 1\"/>";
  const std::string path = write(
      "two_link.urdf",
      "<link name=\"base\"/>" + joint("shoulder", "continuous", "base", "link1", limit) +
          "<link name=\"link1\">" + inertial("10", "0 0 0", "0.7 0 0") + "</link>" +
          joint("elbow", "continuous", "link1", "link2", "<origin xyz=\"0.7 0 0\"/>" + limit) +
          "<link name=\"link2\">" + inertial("5", "0 0 0", "0.5 0 0") + "</link>" +
          joint("tip_joint", "fixed", "link2", "tip", "<origin xyz=\"0.5 0 0\"/>") + "<link name=\"tip\"/>");
  const Model from_urdf = load_urdf(path);
  const Model builtin = builtin_robot("thesis2link");
  ASSERT_EQ(from_urdf.dof(), builtin.dof());
  for (std::size_t i = 0; i < builtin.dof(); ++i) {
    const Link& a = from_urdf.links[i];
    const Link& b = builtin.links[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.joint_name, b.joint_name);
    EXPECT_EQ(a.joint_type, b.joint_type);
    EXPECT_LT((a.placement.translation - b.placement.translation).norm(), kKinematicTol);
    EXPECT_LT((a.placement.rotation - b.placement.rotation).norm(), kKinematicTol);
    EXPECT_LT((a.axis - b.axis).norm(), kKinematicTol);
    EXPECT_LT((inertial_parameters(a.inertia) - inertial_parameters(b.inertia)).norm(), kKinematicTol);
    EXPECT_EQ(a.limits.lower, b.limits.lower);
    EXPECT_EQ(a.limits.upper, b.limits.upper);
    EXPECT_EQ(a.limits.effort, b.limits.effort);
  }
  EXPECT_LT((from_urdf.tool.translation - builtin.tool.translation).norm(), kKinematicTol);
  EXPECT_LT((from_urdf.tool.rotation - builtin.tool.rotation).norm(), kKinematicTol);
  EXPECT_EQ(from_urdf.name, "test");
}

// A link with a payload welded on by fixed joints (with offsets and rotations everywhere) must become one
// body whose mass, first moment and inertia about the link origin are the sums of the parts' (the inertial
// parameters are additive when expressed in one frame). The reference is computed here about the link
// origin directly, not about the combined centre of mass as the loader does.
TEST_F(UrdfFiles, FixedJointsAreMergedPreservingMassProperties) {
  const Mat3 r1 = rpy(0.0, 0.0, 0.3);   // link1's inertial frame
  const Mat3 rp = rpy(0.2, -0.4, 0.5);  // payload frame in link1
  const Vec3 tp(0.5, 0.1, -0.05);
  const Mat3 r2 = rpy(0.1, 0.2, 0.3);  // payload's inertial frame
  const Vec3 tip(0.1, 0.0, 0.02);      // tool frame in the payload frame
  const std::string path = write(
      "merged.urdf",
      "<link name=\"world\"/>" + joint("to_base", "fixed", "world", "base", "<origin xyz=\"0 0 1\"/>") +
          "<link name=\"base\">" + inertial("50", "1 1 1") + "</link>" +
          joint("j1", "revolute", "base", "link1", kLimit + "<axis xyz=\"0 0 1\"/>") +
          "<link name=\"link1\">" + inertial("2", "0.01 0.02 0.03", "0.1 0 0", "0 0 0.3") + "</link>" +
          joint("weld", "fixed", "link1", "payload", "<origin xyz=\"0.5 0.1 -0.05\" rpy=\"0.2 -0.4 0.5\"/>") +
          "<link name=\"payload\">" + inertial("1.5", "0.004 0.005 0.006", "0.05 0 0.02", "0.1 0.2 0.3") +
          "</link>" + joint("tool_joint", "fixed", "payload", "tool", "<origin xyz=\"0.1 0 0.02\"/>") +
          "<link name=\"tool\"/>");
  const Model model = load_urdf(path);
  ASSERT_EQ(model.dof(), 1u);
  EXPECT_EQ(model.links[0].name, "link1");
  // The base (and everything fixed to the world) carries no dynamics; the joint sits 1 m above the world.
  EXPECT_LT((model.links[0].placement.translation - Vec3(0, 0, 1)).norm(), kKinematicTol);

  const Vec3 c1(0.1, 0, 0);
  const Vec3 c2 = rp * Vec3(0.05, 0, 0.02) + tp;
  const Mat3 i1 = r1 * Vec3(0.01, 0.02, 0.03).asDiagonal() * r1.transpose();
  const Mat3 i2 = rp * r2 * Vec3(0.004, 0.005, 0.006).asDiagonal() * r2.transpose() * rp.transpose();
  const auto about_origin = [](double m, const Vec3& c, const Mat3& ic) -> Mat3 {
    return ic + m * (c.dot(c) * Mat3::Identity() - c * c.transpose());
  };
  const RigidBodyInertia& merged = model.links[0].inertia;
  EXPECT_NEAR(merged.mass, 3.5, 1e-15);
  EXPECT_LT((merged.com - (2.0 * c1 + 1.5 * c2) / 3.5).norm(), kKinematicTol);
  EXPECT_LT((merged.inertia_origin() - about_origin(2.0, c1, i1) - about_origin(1.5, c2, i2)).norm(),
            kKinematicTol);
  // The tool frame is the end of the fixed chain.
  EXPECT_LT((model.tool.translation - (rp * tip + tp)).norm(), kKinematicTol);
  EXPECT_LT((model.tool.rotation - rp).norm(), kKinematicTol);
}

TEST_F(UrdfFiles, JointTypesAxesAndLimitsAreRead) {
  const std::string path = write(
      "types.urdf", "<link name=\"base\"/>" +
                        joint("spin", "continuous", "base", "a",
                              "<axis xyz=\"0 0 -2\"/><limit effort=\"5\" velocity=\"3\"/>") +
                        "<link name=\"a\">" + inertial("1") + "</link>" +
                        joint("slide", "prismatic", "a", "b",
                              "<axis xyz=\"0 3 4\"/><limit lower=\"-0.2\" upper=\"0.3\" velocity=\"0.5\" "
                              "effort=\"100\"/>") +
                        "<link name=\"b\">" + inertial("1") + "</link>" +
                        joint("turn", "revolute", "b", "c", kLimit) + "<link name=\"c\">" + inertial("1") +
                        "</link>");
  const Model model = load_urdf(path);
  ASSERT_EQ(model.dof(), 3u);
  EXPECT_EQ(model.links[0].joint_type, JointType::Revolute);
  EXPECT_LT((model.links[0].axis - Vec3(0, 0, -1)).norm(), 1e-15);
  EXPECT_TRUE(std::isinf(model.links[0].limits.lower) && model.links[0].limits.lower < 0);
  EXPECT_TRUE(std::isinf(model.links[0].limits.upper) && model.links[0].limits.upper > 0);
  EXPECT_DOUBLE_EQ(model.links[0].limits.effort, 5.0);
  EXPECT_DOUBLE_EQ(model.links[0].limits.velocity, 3.0);
  EXPECT_EQ(model.links[1].joint_type, JointType::Prismatic);
  EXPECT_LT((model.links[1].axis - Vec3(0, 0.6, 0.8)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(model.links[1].limits.lower, -0.2);
  EXPECT_DOUBLE_EQ(model.links[1].limits.upper, 0.3);
  EXPECT_DOUBLE_EQ(model.links[1].limits.velocity, 0.5);
  EXPECT_DOUBLE_EQ(model.links[1].limits.effort, 100.0);
  // urdfdom's default axis is x.
  EXPECT_LT((model.links[2].axis - Vec3(1, 0, 0)).norm(), 1e-15);
}

TEST_F(UrdfFiles, MissingFileAndMalformedXmlAreReported) {
  const std::string missing = (dir_ / "absent.urdf").string();
  expect_mentions(error_of([&] { load_urdf(missing); }), {missing, "not found"});
  expect_mentions(error_of([&] { load_robot(missing); }), {missing, "not found"});

  const std::string broken = (dir_ / "broken.urdf").string();
  std::ofstream(broken) << "<robot name=\"x\"><link name=\"a\"></robot";
  expect_mentions(error_of([&] { load_urdf(broken); }), {broken, "malformed XML"});

  const std::string bad_number =
      write("bad_number.urdf", "<link name=\"base\"/>" + joint("j", "revolute", "base", "arm", kLimit) +
                                   "<link name=\"arm\"><inertial><mass value=\"heavy\"/></inertial></link>");
  expect_mentions(error_of([&] { load_urdf(bad_number); }), {bad_number, "invalid URDF", "arm", "mass"});
  const std::string bad_origin = write(
      "bad_origin.urdf", "<link name=\"base\"/>" +
                             joint("j", "revolute", "base", "arm", kLimit + "<origin xyz=\"0.1 abc 0\"/>") +
                             "<link name=\"arm\">" + inertial("1") + "</link>");
  expect_mentions(error_of([&] { load_urdf(bad_origin); }), {bad_origin, "invalid URDF", "abc", "origin"});
}

// Each bad physical quantity: the message names the file, the link and the field.
TEST_F(UrdfFiles, BadInertialsNameFileLinkAndField) {
  const auto arm = [&](const std::string& file, const std::string& link_body) {
    return write(file, "<link name=\"base\"/>" + joint("j1", "revolute", "base", "upper_arm", kLimit) +
                           "<link name=\"upper_arm\">" + link_body + "</link>");
  };
  const std::string zero = arm("zero_mass.urdf", inertial("0", "0 0 0"));
  expect_mentions(error_of([&] { load_urdf(zero); }), {zero, "upper_arm", "mass"});
  const std::string negative = arm("negative_mass.urdf", inertial("-1"));
  expect_mentions(error_of([&] { load_urdf(negative); }), {negative, "upper_arm", "mass"});
  const std::string massless = arm("no_inertial.urdf", "");
  expect_mentions(error_of([&] { load_urdf(massless); }), {massless, "upper_arm", "mass"});
  const std::string indefinite = arm("indefinite.urdf", inertial("1", "-0.01 0.01 0.01"));
  expect_mentions(error_of([&] { load_urdf(indefinite); }), {indefinite, "upper_arm", "inertia"});
  // Breaking the triangle inequality loads with a warning naming the link and the amount, and is refused
  // under strict.
  const std::string triangle = arm("triangle.urdf", inertial("1", "0.01 0.01 0.03"));
  const UrdfRobot loaded = read_urdf(triangle);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  expect_mentions(loaded.warnings[0], {"upper_arm", "inertia", "triangle", "0.01 kg m^2"});
  UrdfOptions strict;
  strict.strict = true;
  expect_mentions(error_of([&] { read_urdf(triangle, strict); }),
                  {triangle, "upper_arm", "inertia", "triangle", "strict"});

  // A bad part welded on by a fixed joint is reported by its own name even when the sum would look fine.
  const std::string welded =
      write("welded.urdf", "<link name=\"base\"/>" + joint("j1", "revolute", "base", "upper_arm", kLimit) +
                               "<link name=\"upper_arm\">" + inertial("5", "1 1 1") + "</link>" +
                               joint("weld", "fixed", "upper_arm", "bracket") + "<link name=\"bracket\">" +
                               inertial("0.1", "-0.001 0.001 0.001") + "</link>");
  expect_mentions(error_of([&] { load_urdf(welded); }), {welded, "bracket", "inertia"});
}

TEST_F(UrdfFiles, BadJointsNameFileLinkAndField) {
  for (const std::string type : {"floating", "planar"}) {
    const std::string path =
        write(type + ".urdf", "<link name=\"base\"/>" + joint("free", type, "base", "body", kLimit) +
                                  "<link name=\"body\">" + inertial("1") + "</link>");
    expect_mentions(error_of([&] { load_urdf(path); }), {path, "body", "type", type});
  }

  // A body with two moving joints leaving it is a branch of the tree: both become children of it, numbered
  // depth first, also when the second leaves through a fixed joint.
  const std::string hidden = write(
      "hidden_branch.urdf",
      "<link name=\"base\"/>" + joint("j1", "revolute", "base", "arm", kLimit) + "<link name=\"arm\">" +
          inertial("1") + "</link>" + joint("j2", "revolute", "arm", "finger_a", kLimit) +
          "<link name=\"finger_a\">" + inertial("1") + "</link>" + joint("weld", "fixed", "arm", "plate") +
          "<link name=\"plate\"/>" + joint("j3", "revolute", "plate", "finger_b", kLimit) +
          "<link name=\"finger_b\">" + inertial("1") + "</link>");
  const Model tree = load_urdf(hidden);
  ASSERT_EQ(tree.dof(), 3u);
  EXPECT_EQ(tree.parent(0), kBaseParent);
  EXPECT_EQ(tree.parent(1), 0);
  EXPECT_EQ(tree.parent(2), 0);

  const std::string bad_limits =
      write("bad_limits.urdf", "<link name=\"base\"/>" +
                                   joint("j1", "revolute", "base", "arm",
                                         "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/>") +
                                   "<link name=\"arm\">" + inertial("1") + "</link>");
  expect_mentions(error_of([&] { load_urdf(bad_limits); }), {bad_limits, "arm", "limit"});

  const std::string zero_axis =
      write("zero_axis.urdf", "<link name=\"base\"/>" +
                                  joint("j1", "revolute", "base", "arm", kLimit + "<axis xyz=\"0 0 0\"/>") +
                                  "<link name=\"arm\">" + inertial("1") + "</link>");
  expect_mentions(error_of([&] { load_urdf(zero_axis); }), {zero_axis, "arm", "axis"});

  const std::string rigid =
      write("rigid.urdf", "<link name=\"base\"/>" + joint("weld", "fixed", "base", "arm") +
                              "<link name=\"arm\">" + inertial("1") + "</link>");
  expect_mentions(error_of([&] { load_urdf(rigid); }), {rigid, "base", "joint"});
}

}  // namespace
}  // namespace ntvarm
