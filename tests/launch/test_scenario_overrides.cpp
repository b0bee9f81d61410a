// --set overrides change the parsed document before the checks, so overridden values are checked too.

#include <gtest/gtest.h>

#include "ntvarm/launch/scenario_overrides.hpp"

namespace ntvarm::launch {
namespace {

TEST(ScenarioOverrides, SetsScalarsListsAndNestedKeys) {
  YAML::Node doc = YAML::Load("duration: 10\ncontroller: {controllers: [{type: pd_gravity}]}\n");
  apply_overrides(doc, {"duration=2", "controller.controllers[0].params.kp=[1, 2]", "plant.noise={type: none}"});
  EXPECT_EQ(doc["duration"].as<double>(), 2.0);
  ASSERT_TRUE(doc["controller"]["controllers"][0]["params"]["kp"].IsSequence());
  EXPECT_EQ(doc["controller"]["controllers"][0]["params"]["kp"][1].as<double>(), 2.0);
  EXPECT_EQ(doc["controller"]["controllers"][0]["type"].as<std::string>(), "pd_gravity");
  EXPECT_EQ(doc["plant"]["noise"]["type"].as<std::string>(), "none");
}

TEST(ScenarioOverrides, RejectsMalformedOverrides) {
  YAML::Node doc = YAML::Load("duration: 10\nlist: [1]\n");
  for (const char* bad : {"duration", "=3", "list[4]=1", "duration.x=1", "a[=1", "x=[1, 2"}) {
    YAML::Node copy = YAML::Clone(doc);
    EXPECT_THROW(apply_overrides(copy, {bad}), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace ntvarm::launch
