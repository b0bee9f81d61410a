// The controller registry and the declared parameters (config/field.hpp, config/param_map.hpp): every core
// controller is registered with a declaration that reads what it documents, and the key -> values reader is
// strict about names, sizes, ranges and enum names.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../support/thrown_message.hpp"
#include "ntvarm/config/param_map.hpp"
#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/control/performance_adaptive.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace ntvarm {
namespace {

using testing::message_of;

TEST(ControllerRegistry, EveryCoreControllerIsRegisteredWithItsCapabilities) {
  const ControllerRegistry r = core_controllers();
  const Model arm = builtin_robot("thesis2link");
  for (const std::string type :
       {"pd_gravity", "computed_torque", "variable_structure", "robot_mrac", "slotine_li",
        "self_tuning_computed_torque", "hold", "performance_adaptive"}) {
    ASSERT_NE(r.find(type), nullptr) << type;
    EXPECT_FALSE(r.at(type).doc.empty()) << type;
    EXPECT_FALSE(r.parameter_keys(type).empty()) << type;
    const auto c = r.make(type, arm);
    EXPECT_EQ(c->type(), type);
    // The registry's capability and the controller's own virtual agree.
    EXPECT_EQ(r.at(type).capabilities.takes_parameter_estimates, c->takes_parameter_estimates()) << type;
    EXPECT_EQ(r.at(type).capabilities.adaptive_state, c->adaptive_state().size() > 0) << type;
  }
  EXPECT_THROW(r.at("pid"), std::invalid_argument);
  ControllerRegistry copy = r;
  EXPECT_THROW(copy.add(r.at("hold")), std::invalid_argument);  // a type registers once
}

TEST(ControllerRegistry, EnumsTravelByName) {
  const ControllerRegistry r = core_controllers();
  const auto read = [&](const ControllerParams& p) {
    auto declared = r.read_params("performance_adaptive", p, 2);
    return dynamic_cast<DeclaredParams<PerformanceAdaptiveParams>&>(*declared).value;
  };
  EXPECT_EQ(read({}).integration, AdaptiveLawIntegration::previous_sample_euler);
  EXPECT_EQ(read({{"integration", "exact_hold"}}).integration, AdaptiveLawIntegration::exact_hold);
  const std::string bad = message_of([&] { read({{"integration", "euler"}}); });
  EXPECT_NE(bad.find("previous_sample_euler, current_sample_euler, implicit_euler or exact_hold"),
            std::string::npos)
      << bad;
  EXPECT_NE(message_of([&] { read({{"integration", {1}}}); }), "");  // the old number code is refused
}

TEST(ControllerRegistry, NestedStructsTakeANumberOrTheirFieldsInOrder) {
  const ControllerRegistry r = core_controllers();
  const auto read = [&](const ControllerParams& p) {
    auto declared = r.read_params("performance_adaptive", p, 2);
    return dynamic_cast<DeclaredParams<PerformanceAdaptiveParams>&>(*declared).value;
  };
  // One number: a constant weight (the struct's own defaults for the other fields: transient 0).
  const AdaptationWeight one = read({{"alpha_m", {0.5}}}).alpha_m;
  EXPECT_EQ(one.steady, 0.5);
  EXPECT_EQ(one.transient, 0.0);
  const AdaptationWeight three = read({{"alpha_v", {0.1, 100, 0.2}}}).alpha_v;
  EXPECT_EQ(three.steady, 0.1);
  EXPECT_EQ(three.transient, 100.0);
  EXPECT_EQ(three.time_constant, 0.2);
  // Not given: the declared default, 0.1 + 100 exp(-t/0.1).
  EXPECT_EQ(read({}).alpha_m.transient, 100.0);
  EXPECT_NE(message_of([&] { read({{"alpha_g", {1, 2, 3, 4}}}); }).find("at most 3"), std::string::npos);
  EXPECT_NE(message_of([&] { read({{"alpha_g", {-1}}}); }).find("must be > 0"), std::string::npos);
}

TEST(ControllerRegistry, ShapesRangesAndInfinity) {
  const ControllerRegistry r = core_controllers();
  const auto read = [&](const ControllerParams& p) {
    auto declared = r.read_params("performance_adaptive", p, 2);
    return dynamic_cast<DeclaredParams<PerformanceAdaptiveParams>&>(*declared).value;
  };
  // A diagonal matrix from one value or n.
  EXPECT_EQ(read({{"k", {30}}}).K, 30.0 * Eigen::Matrix2d::Identity());
  EXPECT_EQ(read({{"k", {30, 40}}}).K, Eigen::Vector2d(30, 40).asDiagonal().toDenseMatrix());
  EXPECT_NE(message_of([&] { read({{"k", {1, 2, 3}}}); }).find("'k'"), std::string::npos);
  // initial_A is n x (n + n^2 + 1) = 2 x 7, column-major.
  std::vector<double> a(14);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<double>(i);
  EXPECT_EQ(read({{"initial_A", a}}).initial_A(1, 3), 7.0);
  EXPECT_NE(message_of([&] { read({{"initial_A", {1, 2}}}); }), "");
  // torque_limit may be .inf (off, its default); sigma_0 may not.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(read({{"torque_limit", {inf}}}).torque_limit, inf);
  EXPECT_NE(message_of([&] { read({{"sigma_0", {inf}}}); }), "");
  EXPECT_NE(message_of([&] { read({{"sigma_0", {-1}}}); }).find("must be >= 0"), std::string::npos);
  // Unknown keys name the known ones.
  const std::string unknown = message_of([&] { read({{"alpha_inv", {1}}}); });
  EXPECT_NE(unknown.find("'alpha_inv'"), std::string::npos);
  EXPECT_NE(unknown.find("alpha_m"), std::string::npos);
}

// 2^64 - 1 and 2^63 - 1 have no double: as limits they round up to 2^64 and 2^63, which the integer types
// cannot hold (the conversion is undefined; on x86-64 2^64 came out as 0, turning a seed or a period into 0).
struct WideIntegers {
  std::uint64_t count = 1;
  std::int64_t offset = -1;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(count).doc("a count"));
    a->Visit(NTVARM_FIELD(offset).doc("an offset"));
  }
};

TEST(ControllerRegistry, SixtyFourBitIntegersRefuseValuesTheyCannotHold) {
  const auto read = [](const config::ParamMap& p) {
    WideIntegers w;
    config::ParamMapReader reader(p, 2, "test");
    w.Serialize(&reader);
    reader.finish();
    return w;
  };
  const double two_64 = 18446744073709551616.0, two_63 = 9223372036854775808.0;
  EXPECT_NE(message_of([&] { read({{"count", {two_64}}}); }).find("'count'"), std::string::npos);
  EXPECT_NE(message_of([&] { read({{"offset", {two_63}}}); }).find("'offset'"), std::string::npos);
  // The largest doubles below the limits, and the signed minimum (exact), still read.
  EXPECT_EQ(read({{"count", {std::nextafter(two_64, 0.0)}}}).count, 18446744073709549568ULL);
  EXPECT_EQ(read({{"offset", {std::nextafter(two_63, 0.0)}}}).offset, 9223372036854774784LL);
  EXPECT_EQ(read({{"offset", {-two_63}}}).offset, std::numeric_limits<std::int64_t>::min());
}

}  // namespace
}  // namespace ntvarm
