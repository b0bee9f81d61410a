// The derived frames and the robot description against oracles that share no code with them: the
// two-link arm's closed-form kinematics, and urdfdom (through load_urdf) reading the generated URDF back.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/urdf.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/viz/frame_transforms.hpp"
#include "ntvarm/viz/robot_description.hpp"

namespace ntvarm::viz {
namespace {

using nlohmann::json;

// Composes the transforms of a FrameTransforms message from `root` to `frame`.
Eigen::Isometry3d pose_of(const json& message, const std::string& frame, const std::string& root) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::string at = frame;
  for (int guard = 0; at != root && guard < 64; ++guard) {
    bool found = false;
    for (const json& t : message["transforms"]) {
      if (t["child_frame_id"] != at) continue;
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.translate(Eigen::Vector3d(t["translation"]["x"], t["translation"]["y"], t["translation"]["z"]));
      step.rotate(
          Eigen::Quaterniond(t["rotation"]["w"], t["rotation"]["x"], t["rotation"]["y"], t["rotation"]["z"]));
      pose = step * pose;
      at = t["parent_frame_id"];
      found = true;
      break;
    }
    if (!found) ADD_FAILURE() << "no transform to " << at;
    if (!found) break;
  }
  return pose;
}

TEST(FrameTransforms, TwoLinkToolIsAtTheClosedFormTip) {
  const Model m = thesis_two_link();
  FrameTransformer ft(m, "");
  const double q1 = 0.7, q2 = -1.1;
  const json msg = json::parse(ft.transforms_json(Eigen::Vector2d(q1, q2), 1500000000123ull));
  const Eigen::Isometry3d tool = pose_of(msg, "tool", kBaseFrame);
  // Appendix A: the tip of link 2 at l1 (cos q1, sin q1) + l2 (cos(q1+q2), sin(q1+q2)); 1e-12 m is rounding.
  EXPECT_NEAR(tool.translation().x(), 0.7 * std::cos(q1) + 0.5 * std::cos(q1 + q2), 1e-12);
  EXPECT_NEAR(tool.translation().y(), 0.7 * std::sin(q1) + 0.5 * std::sin(q1 + q2), 1e-12);
  EXPECT_NEAR(tool.translation().z(), 0.0, 1e-12);
  EXPECT_EQ(msg["transforms"][0]["timestamp"]["sec"], 1500);
  EXPECT_EQ(msg["transforms"][0]["timestamp"]["nsec"], 123);
}

TEST(FrameTransforms, ReferenceTreeHangsFromBaseWithItsOwnNames) {
  FrameTransformer ft(thesis_two_link(), kReferencePrefix);
  const json msg = json::parse(ft.transforms_json(Eigen::Vector2d(0.3, 0.2), 0));
  EXPECT_EQ(msg["transforms"][0]["parent_frame_id"], "base");
  EXPECT_EQ(msg["transforms"][0]["child_frame_id"], "reference/base");
  const Eigen::Isometry3d tool = pose_of(msg, "reference/tool", kBaseFrame);
  EXPECT_NEAR(tool.translation().x(), 0.7 * std::cos(0.3) + 0.5 * std::cos(0.5), 1e-12);
}

TEST(FrameTransforms, WrongSizeOrNonFiniteJointsGiveNoMessage) {
  FrameTransformer ft(thesis_two_link(), "");
  EXPECT_TRUE(ft.transforms_json(Eigen::Vector3d(0, 0, 0), 0).empty());
  EXPECT_TRUE(ft.transforms_json(Eigen::Vector2d(0, std::nan("")), 0).empty());
  EXPECT_FALSE(ft.transforms_json(Eigen::Vector2d(0, 0), 0).empty());
}

TEST(FrameTransforms, SchemaIsAJsonSchemaOfFrameTransforms) {
  const json s = json::parse(frame_transforms_schema());
  EXPECT_EQ(s["type"], "object");
  const json item = s["properties"]["transforms"]["items"]["properties"];
  for (const char* key : {"timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"})
    EXPECT_TRUE(item.contains(key)) << key;
}

// The generated URDF read back by urdfdom has the model's kinematics: same tool pose at random q.
TEST(RobotDescription, UrdfReadsBackToTheSameKinematics) {
  // The third: names with XML's special characters (a user's URDF may have them, escaped) come back as
  // they were.
  Model odd = builtin_robot("thesis2link");
  odd.name = "arm <&\"'>";
  odd.links[0].name = "upper&arm";
  odd.links[1].joint_name = "elbow \"2\"";
  for (const std::string name : {"thesis2link", "puma560", "odd"}) {
    const Model m = name == "odd" ? odd : builtin_robot(name);
    const std::string path = (std::filesystem::temp_directory_path() / ("viz_" + name + ".urdf")).string();
    std::ofstream(path) << robot_description_urdf(m, {});
    // load_urdf wants inertias; a visual-only URDF has none, so give each link a unit point mass.
    std::string text;
    {
      std::ifstream in(path);
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::string with_mass;
    std::size_t at = 0;
    for (std::size_t p; (p = text.find("<link name=\"", at)) != std::string::npos;) {
      const std::size_t close = text.find('>', p);
      with_mass +=
          text.substr(at, close + 1 - at) +
          "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
          "izz=\"0.01\"/></inertial>";
      at = close + 1;
    }
    with_mass += text.substr(at);
    std::ofstream(path) << with_mass;
    const Model back = load_urdf(path);
    ASSERT_EQ(back.dof(), m.dof()) << name;
    EXPECT_EQ(back.name, m.name);
    for (std::size_t i = 0; i < m.dof(); ++i) {
      EXPECT_EQ(back.links[i].name, m.links[i].name);
      EXPECT_EQ(back.links[i].joint_name, m.links[i].joint_name);
    }
    Data d1(m), d2(back);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(m.dof()), -0.9, 1.3);
    forward_kinematics(m, d1, q);
    forward_kinematics(back, d2, q);
    const Placement tip1 = d1.base_to_link.back() * m.tool, tip2 = d2.base_to_link.back() * back.tool;
    // rpy printed with 9 significant digits: ~1e-9 rad per joint, times a reach of about a metre.
    EXPECT_LT((tip1.translation - tip2.translation).norm(), 1e-7) << name;
    EXPECT_LT((tip1.rotation - tip2.rotation).norm(), 1e-7) << name;
    std::filesystem::remove(path);
  }
}

}  // namespace
}  // namespace ntvarm::viz
