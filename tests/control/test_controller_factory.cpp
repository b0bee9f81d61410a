#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "../support/thrown_message.hpp"
#include "ntvarm/control/controller_factory.hpp"
#include "ntvarm/control/self_tuning_computed_torque.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using testing::message_of;

TEST(ControllerFactory, BuildsEveryListedTypeWithDefaults) {
  const Model arm = builtin_robot("thesis2link");
  const auto types = controller_types();
  for (const std::string expected : {"pd_gravity", "computed_torque", "variable_structure", "robot_mrac",
                                     "slotine_li", "self_tuning_computed_torque", "hold"}) {
    EXPECT_NE(std::find(types.begin(), types.end(), expected), types.end()) << expected;
  }
  for (const auto& type : types) {
    const auto c = make_controller(type, arm);
    ASSERT_TRUE(c) << type;
    EXPECT_EQ(c->type(), type);
    ControlInput in;
    in.q = in.qd = in.q_desired = in.qd_desired = in.qdd_desired = Eigen::Vector2d(0.1, -0.2);
    in.dt = 1e-3;
    c->reset(in, true);
    EXPECT_TRUE(c->update(in).allFinite()) << type;
    EXPECT_FALSE(controller_parameter_keys(type).empty()) << type;
  }
}

TEST(ControllerFactory, AppliesParameters) {
  const Model arm = builtin_robot("thesis2link");
  ControlInput in;
  in.q = in.qd = in.qd_desired = in.qdd_desired = Eigen::Vector2d::Zero();
  in.q_desired = Eigen::Vector2d(0.1, 0.0);
  // PD + G at q = 0: tau = Kp e + G, so doubling kp changes tau_1 by Kp e.
  const Eigen::VectorXd base = make_controller("pd_gravity", arm)->update(in);
  const Eigen::VectorXd doubled = make_controller("pd_gravity", arm, {{"kp", {800.0}}})->update(in);
  EXPECT_NEAR(doubled(0) - base(0), 40.0, 1e-9);
  const Eigen::VectorXd per_joint = make_controller("pd_gravity", arm, {{"kp", {800.0, 1.0}}})->update(in);
  EXPECT_NEAR(per_joint(0), doubled(0), 1e-12);
  // parameter_scale scales G (and M, V) of the controller's model.
  const Eigen::VectorXd g = make_controller("pd_gravity", arm, {{"kp", {1e-9}}, {"kv", {1e-9}}})->update(in);
  const Eigen::VectorXd g_half =
      make_controller("pd_gravity", arm, {{"kp", {1e-9}}, {"kv", {1e-9}}, {"parameter_scale", {0.5}}})
          ->update(in);
  EXPECT_NEAR(g_half(0), 0.5 * g(0), 1e-6);
  auto stct = make_controller(
      "self_tuning_computed_torque", arm,
      {{"unknown_links", {1.0}}, {"initial_unknown_parameters", std::vector<double>(10, 0.0)}});
  EXPECT_NE(dynamic_cast<SelfTuningComputedTorque*>(stct.get()), nullptr);
}

TEST(ControllerFactory, RejectsUnknownNamesKeysAndBadValues) {
  const Model arm = builtin_robot("thesis2link");
  EXPECT_NE(message_of([&] { make_controller("pid", arm); }).find("'pid'"), std::string::npos);
  EXPECT_NE(message_of([&] {
              make_controller("computed_torque", arm, {{"kq", {1.0}}});
            }).find("'kq'"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              make_controller("robot_mrac", arm, {{"kv", {1.0, 2.0, 3.0}}});
            }).find("'kv'"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              make_controller("robot_mrac", arm, {{"alpha", {1.0, 2.0}}});
            }).find("'alpha'"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              make_controller("slotine_li", arm, {{"sigma", {std::numeric_limits<double>::quiet_NaN()}}});
            }).find("'sigma'"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              make_controller("pd_gravity", arm, {{"damp_velocity_error", {0.5}}});
            }).find("0 or 1"),
            std::string::npos);
  EXPECT_NE(message_of([&] { make_controller("computed_torque", arm, {{"parameter_scale", {-1.0}}}); }), "");
  EXPECT_NE(message_of([&] {
              make_controller(
                  "computed_torque", arm,
                  {{"parameter_scale", {1.0}}, {"model_parameters", std::vector<double>(20, 1.0)}});
            }),
            "");
  EXPECT_NE(message_of([&] {
              make_controller("self_tuning_computed_torque", arm, {{"unknown_links", {1.5}}});
            }),
            "");
  EXPECT_NE(message_of([&] {
              make_controller("self_tuning_computed_torque", arm, {{"initial_unknown_parameters", {1.0}}});
            }).find("initial_unknown_parameters"),
            std::string::npos);
  EXPECT_NE(message_of([&] { make_controller("hold", arm, {{"kp", {0.0}}}); }).find("kp"), std::string::npos);
  EXPECT_NE(message_of([&] { controller_parameter_keys("nope"); }), "");
}

}  // namespace
}  // namespace ntvarm
