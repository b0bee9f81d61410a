// Statistics of each impairment model against its definition. Every tolerance is a number of standard errors
// of the estimate for the sample size used (stated at each check); the streams are seeded, so the checks
// are repeatable, and 5 standard errors leave a false failure at about 6e-7 per check for another seed.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "ntvarm/wire/delay_model.hpp"
#include "ntvarm/wire/distribution.hpp"
#include "ntvarm/wire/duplication.hpp"
#include "ntvarm/wire/gilbert_elliott.hpp"
#include "ntvarm/wire/impairment_chain.hpp"
#include "ntvarm/wire/random_loss.hpp"
#include "ntvarm/wire/random_stream.hpp"
#include "ntvarm/wire/rate_limit.hpp"
#include "ntvarm/wire/reordering.hpp"
#include "ntvarm/wire/state_noise.hpp"

namespace ntvarm::wire {
namespace {

constexpr double kSigmas = 5.0;

struct Moments {
  double mean = 0.0, stddev = 0.0, fourth_ratio = 0.0;  // fourth_ratio = m4 / m2^2 (kurtosis)
};

Moments moments(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double m2 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double d = v - mean;
    m2 += d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m4 /= n;
  return {mean, std::sqrt(m2), m4 / (m2 * m2)};
}

// Standard error of a sample standard deviation: Var(s^2) ~ (m4 - sigma^4) / n, and s = sqrt(s^2), so
// SE(s) ~ sigma sqrt((kurtosis - 1) / (4 n)).
double stddev_standard_error(double sigma, double kurtosis, std::size_t n) {
  return sigma * std::sqrt((kurtosis - 1.0) / (4.0 * static_cast<double>(n)));
}

// Standard error of an estimated proportion p from n independent trials.
double binomial_standard_error(double p, std::size_t n) {
  return std::sqrt(p * (1.0 - p) / static_cast<double>(n));
}

TEST(RandomStream, SameSeedSameSequenceAndLabelsSeparateStreams) {
  RandomStream a(derive_seed(7, "x/loss")), b(derive_seed(7, "x/loss")), c(derive_seed(7, "x/delay")),
      d(derive_seed(8, "x/loss"));
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 1000; ++i) {
    const double va = a.uniform01();
    ASSERT_EQ(va, b.uniform01());
    ASSERT_GE(va, 0.0);
    ASSERT_LT(va, 1.0);
    same_c += va == c.uniform01();
    same_d += va == d.uniform01();
  }
  EXPECT_EQ(same_c, 0);
  EXPECT_EQ(same_d, 0);
}

TEST(RandomStream, UniformAndNormalMoments) {
  // Uniform [0,1): mean 1/2, std 1/sqrt(12), kurtosis 1.8; N(0,1): mean 0, std 1, kurtosis 3.
  const std::size_t n = 200000;
  RandomStream r(derive_seed(1, "moments"));
  std::vector<double> u(n), g(n);
  for (auto& v : u) v = r.uniform01();
  for (auto& v : g) v = r.normal();
  const Moments mu = moments(u), mg = moments(g);
  const double su = 1.0 / std::sqrt(12.0);
  EXPECT_NEAR(mu.mean, 0.5, kSigmas * su / std::sqrt(n));
  EXPECT_NEAR(mu.stddev, su, kSigmas * stddev_standard_error(su, 1.8, n));
  EXPECT_NEAR(mg.mean, 0.0, kSigmas * 1.0 / std::sqrt(n));
  EXPECT_NEAR(mg.stddev, 1.0, kSigmas * stddev_standard_error(1.0, 3.0, n));
  // Kurtosis identifies the shape: SE of the sample kurtosis of a normal sample is sqrt(24 / n).
  EXPECT_NEAR(mg.fourth_ratio, 3.0, kSigmas * std::sqrt(24.0 / n));
}

class DelayDistribution : public ::testing::TestWithParam<DelayParams> {};

TEST_P(DelayDistribution, DrawsMatchTheClippedMoments) {
  const DelayParams p = GetParam();
  const std::size_t n = 100000;
  RandomStream r(derive_seed(3, "delay"));
  std::vector<double> d(n);
  for (auto& v : d) {
    v = draw_delay(p, r);
    ASSERT_GE(v, 0.0);
  }
  if (p.jitter == 0.0) {
    for (double v : d) ASSERT_EQ(v, p.delay);
    return;
  }
  const Moments m = moments(d);
  const double sigma = clipped_stddev(p);
  EXPECT_NEAR(m.mean, clipped_mean(p), kSigmas * sigma / std::sqrt(n));
  EXPECT_NEAR(m.stddev, sigma, kSigmas * stddev_standard_error(sigma, m.fourth_ratio, n));
  if (p.distribution == Distribution::uniform && p.jitter <= p.delay) {
    EXPECT_GE(*std::min_element(d.begin(), d.end()), p.delay - p.jitter);
    EXPECT_LT(*std::max_element(d.begin(), d.end()), p.delay + p.jitter);
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, DelayDistribution,
                         ::testing::Values(DelayParams{0.002, 0.001, Distribution::uniform},
                                           DelayParams{0.002, 0.001, Distribution::normal},
                                           DelayParams{0.001, 0.003, Distribution::uniform},  // clipped at 0
                                           DelayParams{0.001, 0.002, Distribution::normal},   // clipped at 0
                                           DelayParams{0.005, 0.0, Distribution::uniform}));

TEST(DelayModel, ClippedMomentsHaveTheirClosedForms) {
  // Unclipped uniform: mean D, std J/sqrt(3); unclipped normal far from 0: mean D, std J.
  EXPECT_DOUBLE_EQ(clipped_mean({0.002, 0.001, Distribution::uniform}), 0.002);
  EXPECT_NEAR(clipped_stddev({0.002, 0.001, Distribution::uniform}), 0.001 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(clipped_mean({0.01, 0.001, Distribution::normal}), 0.01, 1e-12);
  EXPECT_NEAR(clipped_stddev({0.01, 0.001, Distribution::normal}), 0.001, 1e-9);
  // Normal with mean 0 clipped: E = sigma / sqrt(2 pi).
  EXPECT_NEAR(clipped_mean({0.0, 1.0, Distribution::normal}), 1.0 / std::sqrt(2.0 * M_PI), 1e-12);
  EXPECT_THROW(validate(DelayParams{-1.0, 0.0, Distribution::uniform}), std::invalid_argument);
}

TEST(RandomLoss, RateIsTheProbability) {
  const std::size_t n = 100000;
  for (double p : {0.0, 0.05, 0.3, 1.0}) {
    RandomStream r(derive_seed(4, "loss"));
    std::size_t lost = 0;
    for (std::size_t i = 0; i < n; ++i) lost += draw_random_loss(p, r);
    EXPECT_NEAR(static_cast<double>(lost) / n, p, kSigmas * binomial_standard_error(p, n) + 1e-12) << p;
  }
  EXPECT_THROW(validate_probability(1.5, "loss"), std::invalid_argument);
}

TEST(GilbertElliott, LossRateAndBurstLengthMatchTheChain) {
  // loss_good = 0, loss_bad = 1: the loss indicator is the state of the chain (before its move), so the
  // loss rate is enter / (enter + exit), losses come in runs of geometric length with mean 1/exit and
  // variance (1 - exit)/exit^2. The chain's samples are correlated: the variance of the mean of a
  // two-state chain is pi(1-pi)/n * (1 + lambda)/(1 - lambda), lambda = 1 - enter - exit.
  const GilbertElliottParams p{0.01, 0.2, 0.0, 1.0};
  const std::size_t n = 400000;
  RandomStream r(derive_seed(5, "burst"));
  GilbertElliott ge;
  std::size_t lost = 0, runs = 0, run = 0;
  std::vector<double> lengths;
  for (std::size_t i = 0; i < n; ++i) {
    if (ge.lose(p, r)) {
      ++lost;
      ++run;
    } else if (run > 0) {
      lengths.push_back(static_cast<double>(run));
      ++runs;
      run = 0;
    }
  }
  const double pi = p.stationary_loss(), lambda = 1.0 - p.enter - p.exit;
  EXPECT_NEAR(pi, 0.01 / 0.21, 1e-15);
  const double se_rate = std::sqrt(pi * (1 - pi) / n * (1 + lambda) / (1 - lambda));
  EXPECT_NEAR(static_cast<double>(lost) / n, pi, kSigmas * se_rate);
  const Moments m = moments(lengths);
  const double se_length = std::sqrt((1 - p.exit) / (p.exit * p.exit) / static_cast<double>(runs));
  EXPECT_NEAR(m.mean, p.mean_bad_run(), kSigmas * se_length);
  // Random loss of the same rate has mean run length 1/(1 - rate) ~ 1.05: bursts are what this model adds.
  EXPECT_GT(m.mean, 4.0);
}

TEST(GilbertElliott, LossInBothStates) {
  const GilbertElliottParams p{0.05, 0.1, 0.02, 0.6};
  const std::size_t n = 400000;
  RandomStream r(derive_seed(6, "burst"));
  GilbertElliott ge;
  std::size_t lost = 0;
  for (std::size_t i = 0; i < n; ++i) lost += ge.lose(p, r);
  const double expected = (0.1 * 0.02 + 0.05 * 0.6) / 0.15;
  EXPECT_NEAR(p.stationary_loss(), expected, 1e-15);
  // Bounded by the correlated-chain error of the state (the larger part) plus the binomial one.
  const double pi_b = 0.05 / 0.15, lambda = 1 - 0.15;
  const double se = (0.6 - 0.02) * std::sqrt(pi_b * (1 - pi_b) / n * (1 + lambda) / (1 - lambda)) +
                    binomial_standard_error(expected, n);
  EXPECT_NEAR(static_cast<double>(lost) / n, expected, kSigmas * se);
  EXPECT_THROW(validate(GilbertElliottParams{0.1, 0.0, 0.0, 1.0}), std::invalid_argument);
}

TEST(Duplication, CopiesWithTheProbability) {
  const std::size_t n = 100000;
  RandomStream r(derive_seed(7, "dup"));
  std::size_t twice = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int c = draw_copies(0.1, r);
    ASSERT_TRUE(c == 1 || c == 2);
    twice += c == 2;
  }
  EXPECT_NEAR(static_cast<double>(twice) / n, 0.1, kSigmas * binomial_standard_error(0.1, n));
}

TEST(Reordering, HoldsBackTheFractionByTheGap) {
  const ReorderParams p{0.2, 0.003};
  const std::size_t n = 100000;
  RandomStream r(derive_seed(8, "reorder"));
  std::size_t held = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double extra = draw_reorder_extra(p, r);
    ASSERT_TRUE(extra == 0.0 || extra == p.gap);
    held += extra > 0.0;
  }
  EXPECT_NEAR(static_cast<double>(held) / n, 0.2, kSigmas * binomial_standard_error(0.2, n));
  EXPECT_THROW(validate(ReorderParams{0.1, 0.0}), std::invalid_argument);
}

TEST(StateNoise, ZeroMeanWithTheConfiguredSpreadOnEveryChannel) {
  // Uniform +-a: std a/sqrt(3); normal: std a.
  for (Distribution shape : {Distribution::uniform, Distribution::normal}) {
    const NoiseParams p{0.01, 0.1, shape};
    const std::size_t n = 50000;
    RandomStream r(derive_seed(9, "noise"));
    std::vector<std::vector<double>> channels(4);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> q{1.0, -2.0}, qd{0.5, 0.0};
      ASSERT_TRUE(add_state_noise(p, q, qd, r));
      channels[0].push_back(q[0] - 1.0);
      channels[1].push_back(q[1] + 2.0);
      channels[2].push_back(qd[0] - 0.5);
      channels[3].push_back(qd[1]);
    }
    for (std::size_t c = 0; c < 4; ++c) {
      const double a = c < 2 ? p.q : p.qd, sigma = centered_stddev(shape, a);
      const Moments m = moments(channels[c]);
      EXPECT_NEAR(m.mean, 0.0, kSigmas * sigma / std::sqrt(n)) << c;
      EXPECT_NEAR(m.stddev, sigma,
                  kSigmas * stddev_standard_error(sigma, shape == Distribution::uniform ? 1.8 : 3.0, n))
          << c;
      if (shape == Distribution::uniform) {
        for (double v : channels[c]) ASSERT_LE(std::abs(v), a);
      }
    }
    // Channels are independent: the sample correlation of two channels is within 5/sqrt(n) of 0.
    double cross = 0.0;
    for (std::size_t i = 0; i < n; ++i) cross += channels[0][i] * channels[1][i];
    const double corr = cross / n / (moments(channels[0]).stddev * moments(channels[1]).stddev);
    EXPECT_NEAR(corr, 0.0, kSigmas / std::sqrt(n));
  }
  std::vector<double> q{1.0}, qd{1.0};
  RandomStream r(1);
  EXPECT_FALSE(add_state_noise(NoiseParams{}, q, qd, r));
  EXPECT_EQ(q[0], 1.0);
}

TEST(TokenBucket, PassesBurstPlusRateTimesTime) {
  // 1 kHz input into a 200/s bucket of depth 5: over T = 10 s at most 5 + 200 * 10 pass, and (inputs being
  // far more frequent than tokens) exactly floor(5 + 200 * T) do, give or take the last token.
  const RateLimitParams p{200.0, 5.0};
  TokenBucket bucket;
  std::size_t passed = 0;
  for (int i = 0; i <= 10000; ++i) passed += bucket.admit(p, i * 1e-3);
  EXPECT_GE(passed, 2004u);
  EXPECT_LE(passed, 2005u);
  // The first `burst` samples at one instant pass, the next does not.
  TokenBucket fresh;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(fresh.admit(p, 0.0));
  EXPECT_FALSE(fresh.admit(p, 0.0));
  EXPECT_TRUE(fresh.admit(p, 1.0 / 200.0));
  TokenBucket off;
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(off.admit(RateLimitParams{}, 0.0));
  EXPECT_THROW(validate(RateLimitParams{10.0, 0.5}), std::invalid_argument);
}

TEST(ImpairmentChain, LossesAndDelaysComeFromSeparateStreams) {
  // The same seed gives the same fates; changing the loss does not move the delays.
  ImpairmentSettings s;
  s.delay = {0.002, 0.001, Distribution::normal};
  s.loss = 0.1;
  ImpairmentSettings more_loss = s;
  more_loss.loss = 0.5;
  ImpairmentChain a(s, 11, "t"), b(s, 11, "t"), c(more_loss, 11, "t"), other(s, 12, "t");
  std::size_t lost_a = 0, lost_c = 0, same_other = 0;
  for (int i = 0; i < 10000; ++i) {
    const InputFate fa = a.decide(i * 1e-3), fb = b.decide(i * 1e-3), fc = c.decide(i * 1e-3),
                    fo = other.decide(i * 1e-3);
    ASSERT_EQ(fa.lost, fb.lost);
    ASSERT_EQ(fa.delay, fb.delay);
    ASSERT_EQ(fa.delay, fc.delay);
    lost_a += fa.lost;
    lost_c += fc.lost;
    same_other += fa.delay > 0.0 && fa.delay == fo.delay;  // (clipped draws are all 0)
    if (fa.lost) {
      ASSERT_TRUE(fc.lost);  // the same uniform draw compared with a larger probability
    }
  }
  EXPECT_NEAR(lost_a / 1e4, 0.1, kSigmas * binomial_standard_error(0.1, 10000));
  EXPECT_NEAR(lost_c / 1e4, 0.5, kSigmas * binomial_standard_error(0.5, 10000));
  EXPECT_EQ(same_other, 0u);
}

TEST(ImpairmentChain, RateLimitedInputsAreNotLostAndTakeNoCopies) {
  ImpairmentSettings s;
  s.rate = {100.0, 1.0};
  s.duplicate = 1.0;
  ImpairmentChain chain(s, 1, "t");
  std::size_t limited = 0, delivered = 0;
  for (int i = 0; i < 1000; ++i) {
    const InputFate f = chain.decide(i * 1e-3);
    limited += f.rate_limited;
    if (f.delivered()) {
      ++delivered;
      EXPECT_EQ(f.copies, 2);
    } else {
      EXPECT_EQ(f.copies, 0);
      EXPECT_FALSE(f.lost);
    }
  }
  // 1 + 100 * 0.999 s tokens.
  EXPECT_EQ(delivered, 100u);
  EXPECT_EQ(limited, 900u);
}

}  // namespace
}  // namespace ntvarm::wire
