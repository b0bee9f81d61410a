// A seeded source of random numbers for one impairment of one relay. Every impairment draws from a stream of
// its own, derived from the run's seed and a label ("ntvarm/joint_state/state/loss/robot0"), so changing one
// impairment (or adding a relay) never shifts the draws of another, and two runs with the same seed and the
// same input sequence draw the same numbers. std::mt19937_64 is specified bit for bit by the C++ standard;
// the transformations below are our own (the standard distributions are implementation-defined), so a
// sequence is the same with any standard library.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace ntvarm::wire {

/// A 64-bit seed for the stream `label` of a run seeded with `seed` (FNV-1a of the label, mixed with the
/// seed by SplitMix64).
std::uint64_t derive_seed(std::uint64_t seed, std::string_view label);

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1), 53 random bits.
  double uniform01();
  /// Uniform on [-1, 1).
  double uniform_symmetric() { return 2.0 * uniform01() - 1.0; }
  /// Standard normal (Box-Muller; both values of a pair are used).
  double normal();
  /// True with probability p (p <= 0: never, p >= 1: always; one draw either way).
  bool bernoulli(double p) { return uniform01() < p; }

 private:
  std::mt19937_64 engine_;
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace ntvarm::wire
