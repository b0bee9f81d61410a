// The constant-memory latency histogram the plant and the wire report their percentiles from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "ntvarm/node/latency_histogram.hpp"

namespace ntvarm {
namespace {

// Against the exact figures of the same samples. Percentiles: a bin spans a factor 10^(1/100), and its
// geometric middle is within 10^(1/200) - 1 = 1.16 % of every value in it. Mean and standard deviation are
// running sums, exact up to rounding.
TEST(LatencyHistogram, FiguresAgreeWithTheExactOnes) {
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> latency(std::log(60.0), 0.8);  // us, a long tail as on a busy machine
  LatencyHistogram h;
  std::vector<double> all;
  for (int i = 0; i < 200000; ++i) {
    const double v = latency(rng);
    h.add(v);
    all.push_back(v);
  }
  const double tolerance = std::pow(10.0, 0.5 / LatencyHistogram::kBinsPerDecade) - 1.0;
  for (double p : {0.0, 0.01, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    std::vector<double> v = all;
    const auto k = static_cast<std::size_t>(std::floor(p * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    EXPECT_NEAR(h.percentile(p), v[k], tolerance * v[k] + 1e-12) << "p = " << p;
  }
  EXPECT_EQ(h.max(), *std::max_element(all.begin(), all.end()));
  EXPECT_EQ(h.count(), all.size());
  const double n = static_cast<double>(all.size());
  const double mean = std::accumulate(all.begin(), all.end(), 0.0) / n;
  double sq = 0.0;
  for (double v : all) sq += (v - mean) * (v - mean);
  EXPECT_NEAR(h.mean(), mean, 1e-9 * mean);
  EXPECT_NEAR(h.stddev(), std::sqrt(sq / n), 1e-9 * mean);
}

TEST(LatencyHistogram, ZeroAndEmpty) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentile(0.5), 0.0);
  EXPECT_EQ(h.max(), 0.0);
  for (int i = 0; i < 10; ++i) h.add(0.0);
  h.add(100.0);
  EXPECT_EQ(h.percentile(0.5), 0.0);
  EXPECT_NEAR(h.percentile(1.0), 100.0, 0.0);
}

// The mean and standard deviation of a single sample.
TEST(LatencyHistogram, OneSample) {
  LatencyHistogram one;
  one.add(42.0);
  EXPECT_EQ(one.mean(), 42.0);
  EXPECT_EQ(one.stddev(), 0.0);
  EXPECT_EQ(one.percentile(0.99), 42.0);
}

}  // namespace
}  // namespace ntvarm
