// The recursions take sin and cos of the joint angles from an inline routine (core/src/dynamics/sin_cos.hpp)
// instead of libm: it must be as accurate as libm, below one ulp, everywhere, and its two-at-a-time array
// form must give the same bits as the one-angle form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "../../core/src/dynamics/sin_cos.hpp"

namespace ntvarm::detail {
namespace {

// Error of `got` in units of the last place of the correctly rounded value, against a long double reference.
// The reference (64-bit significand on x86) is 2^-11 ulp of a double accurate, so a measured error below
// 1 ulp is below 1 + 2^-11 ulp of the true value.
double ulps(double got, long double reference) {
  const double r = static_cast<double>(reference);
  const double ulp = std::nextafter(std::abs(r), std::numeric_limits<double>::infinity()) - std::abs(r);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - reference) / ulp);
}

struct Worst {
  double sin = 0.0, cos = 0.0;
  void check(double x) {
    double s, c;
    sin_cos(x, s, c);
    sin = std::max(sin, ulps(s, std::sin(static_cast<long double>(x))));
    cos = std::max(cos, ulps(c, std::cos(static_cast<long double>(x))));
  }
};

TEST(SinCos, BelowOneUlpOverJointAngleRanges) {
  std::mt19937_64 rng(1);
  for (double scale : {1e-8, 1e-3, 1.0, 4.0, 30.0, 1e3, 1e5, 1e6}) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Worst worst;
    for (int i = 0; i < 200000; ++i) worst.check(u(rng));
    EXPECT_LT(worst.sin, 1.0) << "|x| < " << scale;
    EXPECT_LT(worst.cos, 1.0) << "|x| < " << scale;
  }
}

TEST(SinCos, BelowOneUlpNextToMultiplesOfHalfPi) {
  // The worst cases of the argument reduction: the doubles nearest k pi/2 (found in long double), where sin
  // or cos is tiny and the reduced argument keeps only the bits that the extra pieces of pi/2 supply. Every
  // k up to the inline range's end 2^20 is covered; above about 2^17 some of them need the third piece.
  const long double half_pi = 1.570796326794896619231321691639751442L;
  Worst worst;
  for (long k = 1; k * half_pi < 1048576.0L; ++k) {
    const double x = static_cast<double>(k * half_pi);
    for (double y : {x, std::nextafter(x, 0.0), std::nextafter(x, 2e6)}) worst.check(y);
  }
  EXPECT_LT(worst.sin, 1.0);
  EXPECT_LT(worst.cos, 1.0);
}

TEST(SinCos, SpecialArgumentsAreLibm) {
  for (double x :
       {0.0, -0.0, 1e-310, -1e-310, 1048576.0, -3e9, 1e300, std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    double s, c;
    sin_cos(x, s, c);
    const double ls = std::sin(x), lc = std::cos(x);
    if (std::isnan(ls)) {
      EXPECT_TRUE(std::isnan(s)) << x;
      EXPECT_TRUE(std::isnan(c)) << x;
    } else {
      EXPECT_EQ(s, ls) << x;
      EXPECT_EQ(c, lc) << x;
      EXPECT_EQ(std::signbit(s), std::signbit(ls)) << x;
    }
  }
}

TEST(SinCos, ArrayFormIsBitIdenticalToTheScalarForm) {
  // Every kind of argument, in every position of a pair: ordinary ones, the third reduction step, libm's
  // range, non-finite values; odd lengths leave a scalar tail.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  const long double half_pi = 1.570796326794896619231321691639751442L;
  std::vector<double> special = {0.0,
                                 -0.0,
                                 static_cast<double>(412011 * half_pi),  // takes the third reduction step
                                 2e6,
                                 -1e300,
                                 std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> x;
  for (int i = 0; i < 2001; ++i) x.push_back(i % 5 == 0 ? special[(i / 5) % special.size()] : u(rng));
  for (long k = 1; k * half_pi < 1048576.0L; k += 97) x.push_back(static_cast<double>(k * half_pi));
  for (std::size_t length : {x.size(), x.size() - 1, std::size_t{1}, std::size_t{0}}) {
    std::vector<double> s(length), c(length);
    sin_cos(x.data(), length, s.data(), c.data());
    for (std::size_t i = 0; i < length; ++i) {
      double s1, c1;
      sin_cos(x[i], s1, c1);
      EXPECT_EQ(std::memcmp(&s1, &s[i], sizeof(double)), 0) << "sin of " << x[i] << " at " << i;
      EXPECT_EQ(std::memcmp(&c1, &c[i], sizeof(double)), 0) << "cos of " << x[i] << " at " << i;
    }
  }
}

}  // namespace
}  // namespace ntvarm::detail
