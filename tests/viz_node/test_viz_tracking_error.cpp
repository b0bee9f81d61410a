// The tracking error's pairing of states and references by step, against errors written out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "ntvarm/viz/tracking_error.hpp"

namespace ntvarm::viz {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(TrackingError, PairsAStepInEitherOrder) {
  TrackingError t;
  EXPECT_FALSE(t.add_reference({7, 0.014, vec({1.0, 2.0})}));
  const auto e = t.add_state({7, 0.014, vec({0.75, 2.5})});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->step, 7u);
  EXPECT_EQ(e->e, vec({0.25, -0.5}));  // q_d - q, exact in binary
  EXPECT_FALSE(t.add_state({8, 0.016, vec({0.0, 0.0})}));
  const auto f = t.add_reference({8, 0.016, vec({-1.0, 3.0})});
  ASSERT_TRUE(f);
  EXPECT_EQ(f->e, vec({-1.0, 3.0}));
  EXPECT_EQ(f->q_d, vec({-1.0, 3.0}));
  EXPECT_EQ(t.waiting(), 0u);
}

TEST(TrackingError, ForgetsUnpairedEarlierStepsAndStaysBounded) {
  TrackingError t(3);
  EXPECT_FALSE(t.add_state({1, 0.0, vec({0.0})}));
  EXPECT_FALSE(t.add_reference({2, 0.0, vec({0.0})}));  // state 2 lost
  EXPECT_TRUE(t.add_reference({1, 0.0, vec({1.0})}));
  EXPECT_FALSE(t.add_state({3, 0.0, vec({0.0})}));
  EXPECT_TRUE(t.add_reference({3, 0.0, vec({1.0})}));  // reference 2 can never pair now
  EXPECT_EQ(t.waiting(), 0u);
  for (std::uint64_t k = 10; k < 20; ++k) t.add_state({k, 0.0, vec({0.0})});
  EXPECT_EQ(t.waiting(), 3u);
}

TEST(TrackingError, NothingToPlotForMismatchedOrNonFiniteJoints) {
  TrackingError t;
  t.add_state({1, 0.0, vec({0.0, 0.0})});
  EXPECT_FALSE(t.add_reference({1, 0.0, vec({0.0})}));
  t.add_state({2, 0.0, vec({std::numeric_limits<double>::quiet_NaN()})});
  EXPECT_FALSE(t.add_reference({2, 0.0, vec({0.0})}));
  t.add_state({3, std::numeric_limits<double>::infinity(), vec({0.0})});
  EXPECT_FALSE(t.add_reference({3, 0.0, vec({0.0})}));
}

TEST(TrackingError, MessageMatchesItsSchema) {
  const std::string text = tracking_error_json({4, 0.5, vec({1.0}), vec({1.5}), vec({0.5})});
  const nlohmann::json m = nlohmann::json::parse(text);
  const nlohmann::json schema = nlohmann::json::parse(tracking_error_schema());
  for (const auto& [key, value] : m.items()) EXPECT_TRUE(schema["properties"].contains(key)) << key;
  EXPECT_EQ(m["e"], nlohmann::json::array({0.5}));
  EXPECT_EQ(m["step"], 4);
}

}  // namespace
}  // namespace ntvarm::viz
