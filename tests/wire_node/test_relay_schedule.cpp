// The relay's scheduled changes (Relay::request_change) in lockstep: applied in step order whatever order
// they were requested in, each before the first input of a step >= its at_step, each to the settings in force
// at its step. The oracle is the settings text each change names, applied by hand in step order.
#include <gtest/gtest.h>

#include <stdexcept>

#include "ntvarm/wire/relay.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::wire {
namespace {

// A relay with no DDS side: it records the settings it is reconfigured to; the test feeds the steps.
class ScheduleOnlyRelay final : public Relay {
 public:
  using Relay::apply_due_changes;
  using Relay::Relay;
  const transport::ReaderBase& input() const override { throw std::logic_error("no reader"); }
  void set_input_listener(std::function<void()>) override {}
  bool far_side_ready(int) const override { return true; }
  void open_plant_side() override {}
  const transport::WriterBase* output() const override { return nullptr; }
  void take(std::int64_t) override {}
  void release(std::int64_t) override {}
  std::optional<std::int64_t> next_due() const override { return std::nullopt; }
  void count_published(transport::PublishedCounts&) const override {}

  std::vector<std::pair<std::uint64_t, ImpairmentSettings>> applied;  // (step, settings)
  std::uint64_t step = 0;

 protected:
  void reconfigure(const ImpairmentSettings& settings) override { applied.emplace_back(step, settings); }
};

ImpairmentSettings settings(const std::string& text) {
  ImpairmentSettings s;
  apply_settings(s, text, 1e-3);
  return s;
}

struct Fixture {
  WireConfig config;
  std::unique_ptr<ScheduleOnlyRelay> relay;
  Fixture() {
    config.mode = Mode::lockstep;
    config.resolve();
    relay = std::make_unique<ScheduleOnlyRelay>(config, config.relays.front());
  }
  void run_to(std::uint64_t last) {
    for (std::uint64_t k = relay->step; k <= last; ++k) {
      relay->step = k;
      relay->apply_due_changes(k);
    }
    relay->step = last + 1;
  }
};

TEST(RelaySchedule, AChangeForAnEarlierStepThanOneQueuedAppliesAtItsStepAndTheLaterOneOnTopOfIt) {
  Fixture f;
  f.relay->request_change({1, false, "loss=0.5", 20});
  f.relay->request_change({2, false, "delay=3steps", 10});  // earlier step, requested later
  f.run_to(30);
  ASSERT_EQ(f.relay->applied.size(), 2u);
  EXPECT_EQ(f.relay->applied[0].first, 10u);
  EXPECT_EQ(f.relay->applied[0].second, settings("delay=3steps"));
  EXPECT_EQ(f.relay->applied[1].first, 20u);
  EXPECT_EQ(f.relay->applied[1].second, settings("delay=3steps,loss=0.5"));
  EXPECT_EQ(f.relay->active(), settings("delay=3steps,loss=0.5"));
  EXPECT_EQ(f.relay->status().last_request_id, 1u);
}

TEST(RelaySchedule, AResetScheduledEarlierClearsWhatWasInForceBeforeItOnly) {
  Fixture f;
  f.relay->request_change({1, false, "loss=0.1", 0});  // at once
  f.relay->request_change({2, false, "duplicate=0.2", 30});
  f.relay->request_change({3, true, "delay=1steps", 15});
  f.relay->request_change({4, false, "loss=0.3", 15});  // same step: after the reset, in request order
  f.run_to(40);
  ASSERT_EQ(f.relay->applied.size(), 4u);
  EXPECT_EQ(f.relay->applied[0].second, settings("loss=0.1"));
  EXPECT_EQ(f.relay->applied[1].first, 15u);
  EXPECT_EQ(f.relay->applied[1].second, settings("delay=1steps"));
  EXPECT_EQ(f.relay->applied[2].first, 15u);
  EXPECT_EQ(f.relay->applied[2].second, settings("delay=1steps,loss=0.3"));
  EXPECT_EQ(f.relay->applied[3].first, 30u);
  EXPECT_EQ(f.relay->applied[3].second, settings("delay=1steps,loss=0.3,duplicate=0.2"));
}

TEST(RelaySchedule, TwoRunsWithTheSameRequestsInAnotherOrderApplyTheSame) {
  Fixture a, b;
  a.relay->request_change({1, false, "loss=0.5", 20});
  a.relay->request_change({2, false, "delay=3steps", 10});
  b.relay->request_change({2, false, "delay=3steps", 10});
  b.relay->request_change({1, false, "loss=0.5", 20});
  a.run_to(30);
  b.run_to(30);
  EXPECT_EQ(a.relay->applied, b.relay->applied);
}

}  // namespace
}  // namespace ntvarm::wire
