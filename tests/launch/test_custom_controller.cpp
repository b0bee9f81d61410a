// A controller defined in this test alone, registered in a copy of the node's registry: it shows in the
// description, a scenario naming it is accepted with its parameters checked against its declaration, and a
// ControllerHost (the controller node's DDS-free core, in-process: the node binary cannot see test code)
// runs it.
#include <gtest/gtest.h>

#include "ntvarm/controller/controller_host.hpp"
#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/launch/describe.hpp"
#include "ntvarm/launch/scenario.hpp"

namespace ntvarm {
namespace {

struct ConstantTorqueParams {
  Eigen::VectorXd torque = Eigen::VectorXd::Constant(1, 1.0);
  double scale = 1.0;

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(torque).doc("the torque applied").unit("N m").shape(Shape::one_or_per_joint));
    a->Visit(NTVARM_FIELD(scale).doc("a factor on it").positive());
  }
};

class ConstantTorque final : public Controller {
 public:
  ConstantTorque(std::size_t dof, const ConstantTorqueParams& p)
      : tau_(p.torque.size() == 1 ? Eigen::VectorXd::Constant(static_cast<Eigen::Index>(dof), p.torque(0))
                                  : p.torque) {
    tau_ *= p.scale;
  }
  std::string type() const override { return "constant_torque"; }
  void reset(const ControlInput&, bool) override {}
  Eigen::VectorXd update(const ControlInput&) override { return tau_; }

 private:
  Eigen::VectorXd tau_;
};

ControllerRegistry registry_with_constant_torque() {
  ControllerRegistry r = controller::node_controller_registry(false);
  r.add(make_registration<ConstantTorqueParams>("constant_torque", "a constant joint torque (test)",
                                                {.uses_model = false},
                                                [](const Model& m, const ConstantTorqueParams& p) {
                                                  return std::make_unique<ConstantTorque>(m.dof(), p);
                                                }));
  return r;
}

std::string scenario_text(const std::string& params) {
  return "robot: thesis2link\nduration: 1\ncontroller:\n  controllers:\n"
         "    - {name: c, type: constant_torque, params: " +
         params + "}\n";
}

std::string error_of(const std::string& text, const ControllerRegistry& registry) {
  try {
    (void)launch::parse_scenario(YAML::Load(text), "s.yaml", ".", registry);
  } catch (const YamlError& e) {
    return e.what();
  }
  return "";
}

TEST(CustomController, IsDescribed) {
  const ControllerRegistry registry = registry_with_constant_torque();
  EXPECT_NE(launch::describe_controllers(registry, false).find("constant_torque"), std::string::npos);
  const std::string one = launch::describe_controller(registry, "constant_torque", false);
  EXPECT_NE(one.find("torque"), std::string::npos);
  EXPECT_NE(one.find("N m"), std::string::npos);
  EXPECT_NE(one.find("> 0"), std::string::npos);  // scale's declared range
  // The node's own registry does not have it.
  EXPECT_EQ(launch::describe_controllers(controller::node_controller_registry(false), false)
                .find("constant_torque"),
            std::string::npos);
}

TEST(CustomController, ScenarioChecksItsParameters) {
  const ControllerRegistry registry = registry_with_constant_torque();
  const launch::Scenario s = launch::parse_scenario(YAML::Load(scenario_text("{torque: [1, 2], scale: 0.5}")),
                                                    "s.yaml", ".", registry);
  ASSERT_EQ(s.controller.host.controllers.size(), 1u);
  EXPECT_EQ(s.controller.host.controllers[0].type, "constant_torque");
  EXPECT_EQ(error_of(scenario_text("{torqe: 1}"), registry)
                .rfind("s.yaml:5: controller.controllers[0].params.torqe: is unknown", 0),
            0u)
      << error_of(scenario_text("{torqe: 1}"), registry);
  EXPECT_NE(error_of(scenario_text("{torque: [1, 2, 3]}"), registry)
                .find("controller.controllers[0].params.torque"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("{scale: 0}"), registry).find("must be > 0"), std::string::npos);
  // Without the registration the type is unknown.
  EXPECT_NE(error_of(scenario_text("{}"), controller::node_controller_registry(false))
                .find("unknown controller type"),
            std::string::npos);
}

TEST(CustomController, RunsInTheControllerHost) {
  const ControllerRegistry registry = registry_with_constant_torque();
  const launch::Scenario s = launch::parse_scenario(YAML::Load(scenario_text("{torque: [1, 2], scale: 0.5}")),
                                                    "s.yaml", ".", registry);
  const Model model = s.model;
  controller::ControllerHost host(
      s.controller.host,
      [&](const std::string& type, const ControllerParams& params) {
        return registry.make(type, model, params);
      },
      model.dof());
  ControlInput in;
  in.q = in.qd = in.q_desired = in.qd_desired = in.qdd_desired = Eigen::Vector2d::Zero();
  for (std::uint64_t k = 0; k < 3; ++k) {
    in.time = 0.002 * static_cast<double>(k);
    const controller::HostOutput out = host.step(k, in);
    EXPECT_EQ(out.controller, "c");
    EXPECT_EQ(out.tau, Eigen::Vector2d(0.5, 1.0)) << out.tau.transpose();  // 0.5 * [1, 2], exactly
  }
}

}  // namespace
}  // namespace ntvarm
