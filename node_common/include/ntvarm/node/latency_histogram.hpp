// Percentiles of a run's latencies in constant memory: log-spaced bins, 100 per decade from 0.01 us to 10 s,
// so a node's memory stays flat however long it runs (a soak of hours), at a resolution of 2.3 % of the value
// (a percentile is reported as the geometric middle of its bin, within 1.2 % of any value in it). The mean
// and standard deviation are exact (running sums). Used by the plant (command latency, state lateness) and
// the wire (release lateness).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace ntvarm {

class LatencyHistogram {
 public:
  static constexpr double kLowestUs = 0.01;
  static constexpr int kBinsPerDecade = 100;
  static constexpr int kDecades = 9;  // up to 1e7 us = 10 s
  static constexpr int kBins = kBinsPerDecade * kDecades;

  void add(double us) {
    ++count_;
    // Welford's update: stable however many samples a soak adds (NaN leaves the moments NaN, as it should).
    const double delta = us - mean_;
    mean_ += delta / static_cast<double>(count_);
    m2_ += delta * (us - mean_);
    max_ = count_ == 1 ? us : std::max(max_, us);
    min_ = count_ == 1 ? us : std::min(min_, us);
    if (!(us > kLowestUs)) {  // zero, negative (early) and NaN: the lowest bin
      ++below_;
      return;
    }
    const int i = static_cast<int>(std::floor(std::log10(us / kLowestUs) * kBinsPerDecade));
    if (i >= kBins) {
      ++above_;
      return;
    }
    ++bins_[static_cast<std::size_t>(i)];
  }

  std::uint64_t count() const { return count_; }
  double max() const { return count_ ? max_ : 0.0; }
  double mean() const { return mean_; }
  /// The population standard deviation (0 for fewer than two samples).
  double stddev() const { return count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_)) : 0.0; }

  /// The nearest-rank p-quantile (p in [0, 1]); 0 for no samples. Clamped to the exact extremes.
  double percentile(double p) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(std::min<double>(
        static_cast<double>(count_ - 1), std::floor(p * static_cast<double>(count_ - 1) + 0.5)));
    std::uint64_t seen = below_;
    if (rank < seen) return std::min(min_, kLowestUs);
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[static_cast<std::size_t>(i)];
      if (rank < seen) {
        const double middle = kLowestUs * std::pow(10.0, (i + 0.5) / kBinsPerDecade);
        return std::clamp(middle, min_, max_);
      }
    }
    return max_;
  }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t below_ = 0, above_ = 0, count_ = 0;
  double max_ = 0.0, min_ = 0.0, mean_ = 0.0, m2_ = 0.0;
};

}  // namespace ntvarm
