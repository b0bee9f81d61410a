// SamplePairing in-process: pairs by step, releases in step order, skips and counts what cannot be paired.
#include <gtest/gtest.h>

#include <cmath>

#include "ntvarm/estimator/sample_pairing.hpp"

namespace ntvarm::estimator {
namespace {

Eigen::Vector2d v(double a, double b) { return {a, b}; }

TEST(SamplePairing, PairsByStepWhateverArrivesFirst) {
  SamplePairing p(2);
  p.offer_command(0, v(1, 2));
  EXPECT_TRUE(p.take_ready().empty());  // no state yet
  p.offer_state(0, v(0.1, 0.2), v(0, 0));
  p.offer_state(1, v(0.3, 0.4), v(1, 1));
  const auto first = p.take_ready();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].step, 0u);
  EXPECT_EQ(first[0].tau, v(1, 2));
  EXPECT_EQ(first[0].q, v(0.1, 0.2));
  p.offer_command(1, v(3, 4));
  const auto second = p.take_ready();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].step, 1u);
  EXPECT_EQ(p.counts().pairs, 2u);
  EXPECT_EQ(p.counts().missing, 0u);
}

TEST(SamplePairing, SkipsAndCountsBadDuplicateOldAndMissingSamples) {
  SamplePairing p(2);
  p.offer_state(0, v(0, 0), v(0, 0));
  p.offer_command(0, v(1, 1));
  p.offer_command(0, v(9, 9));  // duplicate: the first one is kept
  ASSERT_EQ(p.take_ready().size(), 1u);
  p.offer_state(0, v(0, 0), v(0, 0));             // old
  p.offer_state(1, v(std::nan(""), 0), v(0, 0));  // not finite: step 1 never completes
  p.offer_command(1, v(1, 1));
  p.offer_state(2, Eigen::Vector3d(0, 0, 0), v(0, 0));  // wrong size
  p.offer_state(3, v(0, 0), v(0, 0));
  p.offer_command(3, v(2, 2));
  const auto ready = p.take_ready();
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].step, 3u);
  const PairingCounts& c = p.counts();
  EXPECT_EQ(c.duplicates, 1u);
  EXPECT_EQ(c.old, 1u);
  EXPECT_EQ(c.not_finite, 1u);
  EXPECT_EQ(c.bad_size, 1u);
  EXPECT_EQ(c.missing, 2u);  // steps 1 and 2
  EXPECT_EQ(c.pairs, 2u);
}

}  // namespace
}  // namespace ntvarm::estimator
