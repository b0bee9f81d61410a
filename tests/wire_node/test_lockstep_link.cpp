// The lockstep link's map from the input history to the output of each step, and the realtime release queue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "ntvarm/wire/lockstep_link.hpp"
#include "ntvarm/wire/release_queue.hpp"

namespace ntvarm::wire {
namespace {

InputFate arrives(double delay, int copies = 1) {
  InputFate f;
  f.delay = delay;
  f.copies = copies;
  return f;
}

InputFate lost() {
  InputFate f;
  f.lost = true;
  f.copies = 0;
  return f;
}

TEST(LockstepLink, ConstantDelayGivesTheContentOfStepKMinusD) {
  const double dt = 1e-3;
  LockstepLink<int> link(dt);
  EXPECT_EQ(link.delay_steps(0.005), 5u);
  for (std::uint64_t k = 0; k < 20; ++k) {
    const auto d = link.step(k, static_cast<int>(100 + k), arrives(0.005));
    if (k < 5) {
      EXPECT_TRUE(d.initial) << k;
      EXPECT_EQ(*d.content, 100) << k;  // the first input stands in
      EXPECT_EQ(d.delayed, k > 0);
    } else {
      EXPECT_FALSE(d.initial || d.stale) << k;
      EXPECT_EQ(d.content_step, k - 5);
      EXPECT_EQ(*d.content, static_cast<int>(100 + k - 5));
      EXPECT_TRUE(d.delayed);
    }
    EXPECT_FALSE(d.reordered);
    EXPECT_EQ(d.copies, 1);
  }
  EXPECT_EQ(link.pending(), 5u);
}

TEST(LockstepLink, ZeroDelayPassesEachStepThrough) {
  LockstepLink<int> link(1e-3);
  for (std::uint64_t k = 0; k < 5; ++k) {
    const auto d = link.step(k, static_cast<int>(k), arrives(0.0));
    EXPECT_EQ(*d.content, static_cast<int>(k));
    EXPECT_FALSE(d.delayed || d.stale || d.initial);
  }
}

TEST(LockstepLink, ALostSampleIsReplacedByTheLastDeliveredOne) {
  LockstepLink<int> link(1e-3);
  link.step(0, 0, arrives(0.002));
  link.step(1, 1, arrives(0.002));
  link.step(2, 2, lost());  // would arrive at 4
  link.step(3, 3, arrives(0.002));
  const auto at2 = link.step(4, 4, arrives(0.002));  // step 4: content 2 was lost -> hold content 1
  EXPECT_TRUE(at2.stale);
  EXPECT_EQ(*at2.content, 1);
  EXPECT_TRUE(at2.delayed);
  const auto at5 = link.step(5, 5, arrives(0.002));
  EXPECT_FALSE(at5.stale);
  EXPECT_EQ(*at5.content, 3);
}

TEST(LockstepLink, LostFirstSamplesFallBackToTheFirstInput) {
  LockstepLink<int> link(1e-3);
  const auto d0 = link.step(0, 10, lost());
  EXPECT_TRUE(d0.initial);
  EXPECT_EQ(*d0.content, 10);
  EXPECT_FALSE(d0.delayed);
  const auto d1 = link.step(1, 11, lost());
  EXPECT_TRUE(d1.initial);
  EXPECT_TRUE(d1.delayed);
  const auto d2 = link.step(2, 12, arrives(0.0));
  EXPECT_FALSE(d2.initial);
  EXPECT_EQ(*d2.content, 12);
}

TEST(LockstepLink, ALateSampleAfterANewerOneIsReordered) {
  // Input 1 is held back 3 steps (arrives at 4), input 2..3 have no delay: step 2 delivers 2, step 3
  // delivers 3, step 4 delivers 1 (older than 3: reordered), as a receiver keeping the latest sample would.
  LockstepLink<int> link(1e-3);
  link.step(0, 0, arrives(0.0));
  const auto d1 = link.step(1, 1, arrives(0.003));
  EXPECT_TRUE(d1.stale);
  EXPECT_EQ(*d1.content, 0);
  EXPECT_EQ(*link.step(2, 2, arrives(0.0)).content, 2);
  EXPECT_EQ(*link.step(3, 3, arrives(0.0)).content, 3);
  const auto d4 = link.step(4, 4, arrives(0.001));  // arrives at 5
  EXPECT_EQ(*d4.content, 1);
  EXPECT_TRUE(d4.reordered);
  const auto d5 = link.step(5, 5, arrives(0.0));  // 4 (arrival 5) and 5 (arrival 5): the newer wins
  EXPECT_EQ(*d5.content, 5);
  EXPECT_EQ(d5.superseded, 1u);
  EXPECT_FALSE(d5.reordered);
}

TEST(LockstepLink, DuplicatesAreWrittenTwiceOnlyWhenDelivered) {
  LockstepLink<int> link(1e-3);
  EXPECT_EQ(link.step(0, 0, arrives(0.0, 2)).copies, 2);
  EXPECT_EQ(link.step(1, 1, arrives(0.002, 2)).copies, 1);  // held (stale): once
  EXPECT_EQ(link.step(2, 2, arrives(0.0)).copies, 1);
  EXPECT_EQ(link.step(3, 3, arrives(0.0, 2)).copies,
            2);  // input 1 arrives at 3 together with 3: 3 wins, 1 superseded
}

TEST(LockstepLink, DelaysRoundToWholeStepsAndStepsMustIncrease) {
  LockstepLink<int> link(2e-4);
  EXPECT_EQ(link.delay_steps(0.005), 25u);
  EXPECT_EQ(link.delay_steps(0.00029), 1u);
  EXPECT_EQ(link.delay_steps(0.00031), 2u);
  link.step(3, 3, arrives(0.0));
  EXPECT_THROW(link.step(3, 3, arrives(0.0)), std::invalid_argument);
  EXPECT_THROW(LockstepLink<int>(0.0), std::invalid_argument);
}

TEST(LockstepLink, JumpsInTheInputStepsDeliverTheLastArrival) {
  LockstepLink<int> link(1e-3);
  link.step(0, 0, arrives(0.002));                 // arrives at 2
  link.step(1, 1, arrives(0.002));                 // arrives at 3
  const auto d = link.step(5, 5, arrives(0.002));  // at 5: 0 and 1 have arrived; 1 arrived last
  EXPECT_EQ(*d.content, 1);
  EXPECT_EQ(d.superseded, 1u);
}

// The link's rule written out by brute force: at input step k every delivered input not yet taken whose
// arrival step a_j = j + round(delay_j / dt) is <= k arrives; the newest by (a_j, j) is delivered, the others
// are superseded; none arriving: the last delivered one again (stale), or the first input (initial).
// The wire hands its reader's slot to the link: an input that replaces the content delivered before gets
// that content back in the slot (to reuse its buffers), and what the link delivers is unaffected by what
// the caller then does with the slot.
TEST(LockstepLink, StepSwappingHandsBackTheReplacedContent) {
  LockstepLink<std::vector<int>> link(1e-3);
  std::vector<int> slot{1, 1};
  EXPECT_EQ(*link.step_swapping(0, slot, arrives(0.0)).content, (std::vector<int>{1, 1}));
  slot = {2, 2};
  const auto d1 = link.step_swapping(1, slot, arrives(0.0));
  EXPECT_EQ(*d1.content, (std::vector<int>{2, 2}));
  EXPECT_EQ(slot, (std::vector<int>{1, 1})) << "the content it replaced";
  slot = {3, 3};
  const auto d2 = link.step_swapping(2, slot, lost());  // held: the content of step 1 again
  EXPECT_TRUE(d2.stale);
  EXPECT_EQ(*d2.content, (std::vector<int>{2, 2}));
  slot.assign({9, 9});  // the caller reuses the slot: nothing the link holds changes
  const auto d3 = link.step_swapping(3, slot, arrives(0.001));  // arrives at 4: step 1's content held
  EXPECT_EQ(*d3.content, (std::vector<int>{2, 2}));
  slot = {4, 4};
  const auto d4 = link.step_swapping(4, slot, arrives(0.0));  // 3 and 4 arrive: 4 is delivered
  EXPECT_EQ(*d4.content, (std::vector<int>{4, 4}));
  EXPECT_EQ(d4.superseded, 1u);
}

struct OracleInput {
  std::uint64_t step = 0, arrival = 0;
  int value = 0, copies = 1;
  bool delivered = false, taken = false;
};

TEST(LockstepLink, MixedFatesMatchTheRuleComputedByBruteForce) {
  const double dt = 1e-3;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LockstepLink<int> link(dt);
    std::vector<OracleInput> inputs;
    std::optional<std::size_t> last;
    std::optional<std::uint64_t> newest;
    std::uint64_t k = 0;
    int slot = -1;  // the caller's payload, refilled for every input as the wire's reader slot is
    for (int n = 0; n < 3000; ++n) {
      k += u(rng) < 0.9 ? 1 : 3;  // occasional jumps in the input steps
      // Mostly on time (the transparent wire), with runs of delays, losses and duplicates between.
      const double r = u(rng);
      InputFate fate = r < 0.6    ? arrives(0.0)
                       : r < 0.75 ? arrives(dt * std::floor(1 + 4 * u(rng)))
                       : r < 0.9  ? lost()
                                  : arrives(0.0, 2);
      OracleInput in{k, k + link.delay_steps(fate.delay), n, fate.copies, fate.delivered(), false};
      inputs.push_back(in);
      slot = n;
      const auto d = link.step_swapping(k, slot, fate);

      std::optional<std::size_t> arrived;
      std::size_t count = 0;
      for (std::size_t j = 0; j < inputs.size(); ++j) {
        OracleInput& c = inputs[j];
        if (!c.delivered || c.taken || c.arrival > k) continue;
        c.taken = true;
        ++count;
        if (!arrived || std::make_pair(c.arrival, c.step) >
                            std::make_pair(inputs[*arrived].arrival, inputs[*arrived].step))
          arrived = j;
      }
      std::size_t content = 0;
      bool stale = false, initial = false, reordered = false;
      int copies = 1;
      if (arrived) {
        content = *arrived;
        copies = inputs[content].copies;
        reordered = newest && inputs[content].step < *newest;
        newest = newest ? std::max(*newest, inputs[content].step) : inputs[content].step;
        last = content;
      } else if (last) {
        content = *last;
        stale = true;
      } else {
        initial = true;
      }
      const std::string at = "seed " + std::to_string(seed) + " step " + std::to_string(k);
      ASSERT_EQ(*d.content, inputs[content].value) << at;
      EXPECT_EQ(d.content_step, inputs[content].step) << at;
      EXPECT_EQ(d.stale, stale) << at;
      EXPECT_EQ(d.initial, initial) << at;
      EXPECT_EQ(d.delayed, inputs[content].step < k) << at;
      EXPECT_EQ(d.reordered, reordered) << at;
      EXPECT_EQ(d.copies, copies) << at;
      EXPECT_EQ(d.superseded, arrived ? count - 1 : 0u) << at;
    }
  }
}

TEST(ReleaseQueue, ReleasesInDueOrderTiesInArrivalOrder) {
  ReleaseQueue<int> q;
  q.push(300, 1);
  q.push(100, 2);
  q.push(300, 3);
  q.push(200, 4);
  EXPECT_EQ(*q.next_due(), 100);
  EXPECT_FALSE(q.pop_due(99));
  EXPECT_EQ(*q.pop_due(100), 2);
  EXPECT_FALSE(q.pop_due(150));
  EXPECT_EQ(*q.pop_due(1000), 4);
  EXPECT_EQ(*q.pop_due(1000), 1);
  EXPECT_EQ(*q.pop_due(1000), 3);
  EXPECT_TRUE(q.empty());
  EXPECT_FALSE(q.next_due());
}

}  // namespace
}  // namespace ntvarm::wire
