// viz_node's --duration: a time too long for the steady clock's nanoseconds (int64: about 292 years) must run
// until stopped, like 0, not end at once. 10^10 s is 10^19 ns; converted unchecked, the deadline wrapped into
// the past and the viewer returned as soon as it had started.
#include <gtest/gtest.h>

#include <chrono>

#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/viz/viz_node.hpp"

namespace ntvarm::viz {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

TEST(VizDuration, ADurationPastTheClocksRangeRunsUntilStopped) {
  VizOptions o;
  o.domain_id = static_cast<std::uint32_t>(transport::test_domain_id());
  o.port = 0;
  o.web_dir = NTVARM_VIZ_WEB_DIR;
  o.duration_s = 1e10;
  const auto started = Clock::now();
  run_viz_node(o, [&] { return Clock::now() - started > 500ms; });
  EXPECT_GE(Clock::now() - started, 500ms);
}

}  // namespace
}  // namespace ntvarm::viz
