// sin and cos of the joint angles for the dynamics recursions: inline, both at once, two angles at a time
// where the compiler offers vectors of two doubles.
//
// A libm call costs about as much as the rest of a link's Newton-Euler step and makes every live register
// spill around it. Joint angles are moderate, so a Cody-Waite reduction by pi/2 in three exact steps
// (good to about 150 bits where cancellation near a multiple of pi/2 needs it) followed by the
// minimax kernels of fdlibm on [-pi/4, pi/4] gives both values with an error below one ulp, the accuracy of
// libm itself. Arguments of magnitude 2^20 or more, and non-finite ones, go to libm.
//
// The reduction constants and kernel polynomials are those of fdlibm (e_rem_pio2.c, k_sin.c, k_cos.c):
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunPro, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted, provided that this
//   notice is preserved.
#pragma once

#include <math.h>  // sincos (glibc)

#include <cmath>
#include <cstddef>

#include "hot_inline.hpp"

namespace ntvarm::detail {

namespace sin_cos_constants {
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kRoundShift = 6755399441055744.0;  // 1.5 * 2^52
// pi/2 = p1 + p2 + p3 + p3t, the first three with 33 significant bits so that fn * p_k is exact.
constexpr double kP1 = 1.57079632673412561417e+00;
constexpr double kP2 = 6.07710050630396597660e-11;
constexpr double kP2t = 2.02226624879595063154e-21;
constexpr double kP3 = 2.02226624871116645580e-21;
constexpr double kP3t = 8.47842766036889956997e-32;
// __kernel_sin and __kernel_cos.
constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                 kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                 kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                 kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                 kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
// Beyond this, and for NaN, libm does the work.
constexpr double kInlineLimit = 1048576.0;  // 2^20
// Where the reduced argument has lost so many bits to cancellation that the third piece of pi/2 is needed.
constexpr double kCancellation = 0x1p-45;
}  // namespace sin_cos_constants

/// The reduced argument y0 + y1 = x - n pi/2 after two Cody-Waite steps (good to ~118 bits), for any type
/// with double arithmetic (double, or a vector of doubles).
template <class T>
inline void reduce_two_steps(T x, T fn, T& r, T& w, T& y0) {
  using namespace sin_cos_constants;
  r = x - fn * kP1;  // exact: fn p1 is exact and within a factor of two of x
  const T t = r;
  w = fn * kP2;
  r = t - w;
  w = fn * kP2t - ((t - r) - w);  // with the rounding error of r
  y0 = r - w;
}

/// x is within 2^-45 |x| of a multiple of pi/2: r = t - w above was exact, and the third piece of pi/2
/// restores the bits lost to cancellation (fdlibm's third iteration).
inline void reduce_third_step(double fn, double& r, double& w, double& y0) {
  using namespace sin_cos_constants;
  const double t = r;
  w = fn * kP3;
  r = t - w;
  w = fn * kP3t - ((t - r) - w);
  y0 = r - w;
}

/// sin and cos of the reduced argument y0 + y1, |y0| <= pi/4 (+ a few ulps): fdlibm's kernels.
template <class T>
inline void kernels(T y0, T y1, T& sin_r, T& cos_r) {
  using namespace sin_cos_constants;
  const T z = y0 * y0;
  const T v = z * y0;
  const T rs = kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)));
  sin_r = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * kS1);
  const T z2 = z * z;
  const T rc = z * (kC1 + z * (kC2 + z * kC3)) + z2 * z2 * (kC4 + z * (kC5 + z * kC6));
  const T hz = 0.5 * z;
  const T one_minus_hz = 1.0 - hz;
  cos_r = one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * rc - y0 * y1));
}

/// sin(x) and cos(x) with an error below 1 ulp each.
inline void sin_cos(double x, double& s, double& c) {
  using namespace sin_cos_constants;
  if (!(std::abs(x) < kInlineLimit)) {  // also NaN
#if defined(__GLIBC__)
    ::sincos(x, &s, &c);
#else
    s = std::sin(x);
    c = std::cos(x);
#endif
    return;
  }
  // n = nearest integer to x 2/pi; adding and removing 1.5 2^52 rounds to an integer in the default
  // rounding mode without a libm call.
  const double fn = (x * kTwoOverPi + kRoundShift) - kRoundShift;
  const int n = static_cast<int>(fn);
  double r, w, y0;
  reduce_two_steps(x, fn, r, w, y0);
  if (std::abs(y0) < kCancellation * std::abs(x)) reduce_third_step(fn, r, w, y0);
  const double y1 = (r - y0) - w;
  double sin_r, cos_r;
  kernels(y0, y1, sin_r, cos_r);
  // x = n pi/2 + r: rotate by the quadrant.
  const bool swap = (n & 1) != 0;
  const double s_abs = swap ? cos_r : sin_r;
  const double c_abs = swap ? sin_r : cos_r;
  s = (n & 2) != 0 ? -s_abs : s_abs;
  c = ((n + 1) & 2) != 0 ? -c_abs : c_abs;
}

/// s[i], c[i] = sin(x[i]), cos(x[i]) for i < count: the same operations as sin_cos, so the same results
/// bit for bit, two at a time where the compiler has vectors of two doubles (SSE2 on x86-64).
NTVARM_HOT_INLINE void sin_cos(const double* x, std::size_t count, double* s, double* c) {
  std::size_t i = 0;
#if defined(__GNUC__)
  using namespace sin_cos_constants;
  using V2 = double __attribute__((vector_size(16)));
  using M2 = long long __attribute__((vector_size(16)));
  const M2 sign_bit = {static_cast<long long>(0x8000000000000000ull),
                       static_cast<long long>(0x8000000000000000ull)};
  for (; i + 2 <= count; i += 2) {
    const V2 xv = {x[i], x[i + 1]};
    const V2 ax = (V2)((M2)xv & ~sign_bit);
    const V2 shifted = xv * kTwoOverPi + kRoundShift;
    const V2 fn = shifted - kRoundShift;
    V2 r, w, y0;
    reduce_two_steps(xv, fn, r, w, y0);
    const V2 ay0 = (V2)((M2)y0 & ~sign_bit);
    const M2 scalar_lanes = ~(ax < kInlineLimit) | (ay0 < kCancellation * ax);  // NaN compares false
    if (scalar_lanes[0] | scalar_lanes[1]) {  // rare: libm's range, NaN, or the third reduction step
      sin_cos(x[i], s[i], c[i]);
      sin_cos(x[i + 1], s[i + 1], c[i + 1]);
      continue;
    }
    const V2 y1 = (r - y0) - w;
    V2 sin_r, cos_r;
    kernels(y0, y1, sin_r, cos_r);
    // The quadrant n sits in the low bits of the shifted value (1.5 2^52 + n), two's complement included.
    const M2 n = (M2)shifted;
    const M2 swap = -(n & 1);
    const M2 s_abs = ((M2)cos_r & swap) | ((M2)sin_r & ~swap);
    const M2 c_abs = ((M2)sin_r & swap) | ((M2)cos_r & ~swap);
    const V2 sv = (V2)(s_abs ^ ((n & 2) << 62));
    const V2 cv = (V2)(c_abs ^ (((n + 1) & 2) << 62));
    s[i] = sv[0];
    s[i + 1] = sv[1];
    c[i] = cv[0];
    c[i + 1] = cv[1];
  }
#endif
  for (; i < count; ++i) sin_cos(x[i], s[i], c[i]);
}

}  // namespace ntvarm::detail
