#include <cstring>

#include "ancestor_axes.hpp"
#include "joint_step.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "size_check.hpp"
#include "x_turn_chain.hpp"

namespace ntvarm {

namespace {

using BodyRegressor = Eigen::Matrix<double, 6, 10>;
using detail::FixedRotation;

// Link k's motion in its frame: angular velocity w, angular acceleration dw, origin acceleration a (gravity
// included), and |w|^2.
struct LinkMotion {
  double w0, w1, w2, d0, d1, d2, a0, a1, a2, ww;
};

LinkMotion link_motion(const Data& data, std::size_t k) {
  const Vec3& w = data.angular_velocity[k];
  const Vec3& dw = data.angular_acceleration[k];
  const Vec3& a = data.origin_acceleration[k];
  return {w.x(), w.y(), w.z(), dw.x(), dw.y(), dw.z(), a.x(), a.y(), a.z(), w.squaredNorm()};
}

struct Row {
  double y[10];
};

// u^T Yb_k for one axis u = (u_w, u_v) in link k's frame, the row's ten entries:
//   u^T Yb_k = [u_v . a,  w x (w x u_v) - dw x u_v + a x u_w,  sym(u_w, dw) + sym(u_w x w, w)].
NTVARM_HOT_INLINE Row block_row(const LinkMotion& m, double wx, double wy, double wz, double vx, double vy,
                                double vz) {
  Row r;
  r.y[0] = vx * m.a0 + vy * m.a1 + vz * m.a2;
  // w x (w x u_v) = w (w . u_v) - u_v |w|^2
  const double wv = m.w0 * vx + m.w1 * vy + m.w2 * vz;
  r.y[1] = m.w0 * wv - vx * m.ww - (m.d1 * vz - m.d2 * vy) + (m.a1 * wz - m.a2 * wy);
  r.y[2] = m.w1 * wv - vy * m.ww - (m.d2 * vx - m.d0 * vz) + (m.a2 * wx - m.a0 * wz);
  r.y[3] = m.w2 * wv - vz * m.ww - (m.d0 * vy - m.d1 * vx) + (m.a0 * wy - m.a1 * wx);
  // e = u_w x w
  const double ex = wy * m.w2 - wz * m.w1;
  const double ey = wz * m.w0 - wx * m.w2;
  const double ez = wx * m.w1 - wy * m.w0;
  r.y[4] = wx * m.d0 + ex * m.w0;
  r.y[5] = wx * m.d1 + wy * m.d0 + ex * m.w1 + ey * m.w0;
  r.y[6] = wy * m.d1 + ey * m.w1;
  r.y[7] = wx * m.d2 + wz * m.d0 + ex * m.w2 + ez * m.w0;
  r.y[8] = wy * m.d2 + wz * m.d1 + ey * m.w2 + ez * m.w1;
  r.y[9] = wz * m.d2 + ez * m.w2;
  return r;
}

// How block_rows first carries the axes from the parent's frame into link k's (u <- X^-1 u, as
// axes_to_child), in place: not at all (None: they are in link k's frame already), through the formed
// rotation r (General), or as the signed permutation and plane rotation of a FixedRotation.
enum class Carry { None, General, Identity, QuarterTurnX, MinusQuarterTurnX };

// Rows j < count of column block k of Y from the axes u_j and link k's motion m, written to the ten
// columns y0..y9, after carrying each axis by (r or c, s; t) as C says. One pass over j: each axis is
// loaded once and the loop's overhead paid once. The column pointers are separate restrict parameters so
// that the loop vectorizes without run-time alias checks.
template <Carry C>
void block_rows(const Mat3& r, const Vec3& t, double c, double s, const LinkMotion& m, Eigen::Index count,
                double* __restrict uwx, double* __restrict uwy, double* __restrict uwz,
                double* __restrict uvx, double* __restrict uvy, double* __restrict uvz, double* __restrict y0,
                double* __restrict y1, double* __restrict y2, double* __restrict y3, double* __restrict y4,
                double* __restrict y5, double* __restrict y6, double* __restrict y7, double* __restrict y8,
                double* __restrict y9) {
  const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2),
               r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2), tx = t.x(), ty = t.y(), tz = t.z();
  for (Eigen::Index j = 0; j < count; ++j) {
    double wx = uwx[j], wy = uwy[j], wz = uwz[j], vx = uvx[j], vy = uvy[j], vz = uvz[j];
    if constexpr (C != Carry::None) {
      const double px = wx, py = wy, pz = wz;
      const double lx = vx - (ty * pz - tz * py);
      const double ly = vy - (tz * px - tx * pz);
      const double lz = vz - (tx * py - ty * px);
      if constexpr (C == Carry::General) {
        wx = r00 * px + r10 * py + r20 * pz;
        wy = r01 * px + r11 * py + r21 * pz;
        wz = r02 * px + r12 * py + r22 * pz;
        vx = r00 * lx + r10 * ly + r20 * lz;
        vy = r01 * lx + r11 * ly + r21 * lz;
        vz = r02 * lx + r12 * ly + r22 * lz;
      } else {
        constexpr FixedRotation kF = C == Carry::Identity       ? FixedRotation::Identity
                                     : C == Carry::QuarterTurnX ? FixedRotation::QuarterTurnX
                                                                : FixedRotation::MinusQuarterTurnX;
        detail::to_child<kF>(c, s, px, py, pz, wx, wy, wz);
        detail::to_child<kF>(c, s, lx, ly, lz, vx, vy, vz);
      }
      uwx[j] = wx;
      uwy[j] = wy;
      uwz[j] = wz;
      uvx[j] = vx;
      uvy[j] = vy;
      uvz[j] = vz;
    }
    const Row row = block_row(m, wx, wy, wz, vx, vy, vz);
    y0[j] = row.y[0];
    y1[j] = row.y[1];
    y2[j] = row.y[2];
    y3[j] = row.y[3];
    y4[j] = row.y[4];
    y5[j] = row.y[5];
    y6[j] = row.y[6];
    y7[j] = row.y[7];
    y8[j] = row.y[8];
    y9[j] = row.y[9];
  }
}

// block_rows with the axes at u (arrays ld apart) and the block at y (columns `rows` apart).
template <Carry C>
void block_rows(const Mat3& r, const Vec3& t, double c, double s, const LinkMotion& m, Eigen::Index count,
                double* u, Eigen::Index ld, double* y, Eigen::Index rows) {
  block_rows<C>(r, t, c, s, m, count, u, u + ld, u + 2 * ld, u + 3 * ld, u + 4 * ld, u + 5 * ld, y, y + rows,
                y + 2 * rows, y + 3 * rows, y + 4 * rows, y + 5 * rows, y + 6 * rows, y + 7 * rows,
                y + 8 * rows, y + 9 * rows);
}

// Row k of block k for a revolute joint about link k's own z axis: regressor_block's formulas with u = e_z
// (u_w = e_z, u_v = 0), where every term with a zero factor drops out exactly.
void own_z_axis_row(const Vec3& w, const Vec3& dw, const Vec3& a, double* y, Eigen::Index rows) {
  const double w0 = w.x(), w1 = w.y(), w2 = w.z();
  y[0] = 0.0;
  y[rows] = a.y();
  y[2 * rows] = -a.x();
  y[3 * rows] = 0.0;
  y[4 * rows] = -w1 * w0;  // e = e_z x w = (-w1, w0, 0)
  y[5 * rows] = -w1 * w1 + w0 * w0;
  y[6 * rows] = w0 * w1;
  y[7 * rows] = dw.x() + -w1 * w2;
  y[8 * rows] = dw.y() + w0 * w2;
  y[9 * rows] = dw.z();
}

// Rows first..rows-1 of the ten columns at y (`rows` apart) set to zero: the joints after link k do not
// support it. Plain stores, which cost less than one fill of the whole matrix; GCC would turn each column's
// short run into a memset call, which costs more than both, unless told not to.
#if defined(__GNUC__) && !defined(__clang__)
[[gnu::optimize("no-tree-loop-distribute-patterns")]]
#endif
void zero_rows_below(double* y, Eigen::Index rows, Eigen::Index first) {
  for (Eigen::Index c = 0; c < 10; ++c) {
    for (Eigen::Index j = first; j < rows; ++j) y[c * rows + j] = 0.0;
  }
}

// The regressor of an x_turn_chain (after x_turn_link_accelerations). Row j of block k is u^T Yb_k for
// joint j's axis u = (u_w, u_v) carried into link k's frame, and u^T Yb_k is linear in u with coefficients
// that depend on link k's motion only:
//   y0 = a . u_v,  (y1, y2, y3) = A u_v + a x u_w,  A = w w^T - |w|^2 I - [dw]x,  (y4 .. y9) = B u_w,
// block_row's closed form regrouped (36 multiplications instead of 48). They are formed once per link, with
// the link's joint geometry beside them. Each axis is then carried outwards through the chain in registers,
// two axes (joints j and j + 1, adjacent rows of Y) at a time in the two lanes of a vector, so that each step
// writes both rows of a column with one store and the two carries share one chain of dependent operations.
#if defined(__GNUC__)
using Pair = double __attribute__((vector_size(16), may_alias));
#else
struct Pair {
  double v[2];
  double& operator[](int i) { return v[i]; }
  double operator[](int i) const { return v[i]; }
  friend Pair operator+(Pair a, Pair b) { return {{a.v[0] + b.v[0], a.v[1] + b.v[1]}}; }
  friend Pair operator-(Pair a, Pair b) { return {{a.v[0] - b.v[0], a.v[1] - b.v[1]}}; }
  friend Pair operator*(Pair a, Pair b) { return {{a.v[0] * b.v[0], a.v[1] * b.v[1]}}; }
  friend Pair operator-(Pair a) { return {{-a.v[0], -a.v[1]}}; }
};
#endif

// Per link, in Pairs (each number in both lanes).
namespace row_layout {
constexpr int kA = 0;        // A, row-major
constexpr int kB = 9;        // B, row-major (6 x 3)
constexpr int kAcc = 27;     // a
constexpr int kOffset = 30;  // the placement translation t
constexpr int kTurn =
    33;  // placement rotation entries P(1,1), P(2,1), P(1,2), P(2,2), if kRotation is General
constexpr int kCos = 37, kSin = 38;
constexpr int kRotation = 39;  // detail::fixed_rotation of the link, in the first bytes
constexpr int kSize = 40;
}  // namespace row_layout

Pair both(double x) { return Pair{x, x}; }

// Link k's coefficients from its motion (w, dw, a, each number in both lanes: the forward pass runs on
// Pairs for this, so that nothing needs to be broadcast here). A's diagonal is stored negated and B's
// entries that are the negatives of others (b2 = -b8, b6 = -b15, b16 = -b1) not at all: rows_of subtracts
// instead. kFull = false (link 0, which no joint before it carries an axis through) keeps only what
// joint k's own row needs. Every load comes before the first store, which as far as the compiler knows
// might alias them, so that the forward pass's broadcasts of the same numbers serve here too.
template <bool kFull>
NTVARM_HOT_INLINE void x_turn_row_coefficients(const Model& model, Data& data, std::size_t k, Pair w0,
                                               Pair w1, Pair w2, Pair d0, Pair d1, Pair d2, Pair a0, Pair a1,
                                               Pair a2) {
  using namespace row_layout;
  Pair* const e = reinterpret_cast<Pair*>(data.row_coefficients.data()) + kSize * k;
  const Pair p00 = w0 * w0, p11 = w1 * w1, p22 = w2 * w2, p01 = w0 * w1, p02 = w0 * w2, p12 = w1 * w2;
  Pair* const b = e + kB;
  if constexpr (!kFull) {
    e[kAcc] = a0, e[kAcc + 1] = a1;
    b[5] = p00 - p11, b[8] = p01, b[11] = d0 - p12, b[14] = d1 + p02, b[17] = d2;
    return;
  } else {
    const Link& link = model.links[k];
    const Vec3& t = link.placement.translation;
    const double* r = link.placement.rotation.data();
    const auto kk = static_cast<Eigen::Index>(k);
    const Pair tx = both(t.x()), ty = both(t.y()), tz = both(t.z());
    const Pair r4 = both(r[4]), r5 = both(r[5]), r7 = both(r[7]), r8 = both(r[8]);
    const Pair c = both(data.joint_cos(kk)), s = both(data.joint_sin(kk));
    // x_turn_chain has checked the rest of fixed_rotation's conditions.
    const FixedRotation rotation = detail::quarter_turn_kind(r);
    // A (diagonal negated)
    e[0] = p11 + p22, e[1] = p01 + d2, e[2] = p02 - d1;
    e[3] = p01 - d2, e[4] = p00 + p22, e[5] = p12 + d0;
    e[6] = p02 + d1, e[7] = p12 - d0, e[8] = p00 + p11;
    // B
    b[0] = d0, b[1] = p02;
    b[3] = d1 - p02, b[4] = d0 + p12, b[5] = p00 - p11;
    b[7] = d1, b[8] = p01;
    b[9] = d2 + p01, b[10] = p22 - p00, b[11] = d0 - p12;
    b[12] = p11 - p22, b[13] = d2 - p01, b[14] = d1 + p02;
    b[15] = p12, b[17] = d2;
    e[kAcc] = a0, e[kAcc + 1] = a1, e[kAcc + 2] = a2;
    e[kOffset] = tx, e[kOffset + 1] = ty, e[kOffset + 2] = tz;
    if (rotation == FixedRotation::General) {  // the only carry that reads them
      e[kTurn] = r4, e[kTurn + 1] = r5, e[kTurn + 2] = r7, e[kTurn + 3] = r8;
    }
    e[kCos] = c, e[kSin] = s;
    std::memcpy(e + kRotation, &rotation, sizeof rotation);
  }
}

// Two axes u = (p, q, r; x, y, z), one per lane.
struct AxisPair {
  Pair p, q, r, x, y, z;
};

// Lane 1 set to e_z (a joint's own axis in its own frame), lane 0 kept: with bit masks, so that the lanes
// stay in registers.
NTVARM_HOT_INLINE void first_lane_only(AxisPair& u) {
#if defined(__GNUC__)
  using Bits = long long __attribute__((vector_size(16)));
  const Bits low = {-1, 0};
  const auto keep = [&](Pair v) { return (Pair)((Bits)v & low); };
  u.p = keep(u.p), u.q = keep(u.q), u.x = keep(u.x), u.y = keep(u.y), u.z = keep(u.z);
  u.r = (Pair)((Bits)u.r & low) + Pair{0.0, 1.0};
#else
  u.p[1] = 0.0, u.q[1] = 0.0, u.r[1] = 1.0, u.x[1] = 0.0, u.y[1] = 0.0, u.z[1] = 0.0;
#endif
}

// u <- X^-1 u through link k (coefficients e): the lever v - t x w, then both parts rotated by R^T, as a
// signed permutation and a plane rotation where P is the identity or a quarter turn (F, as in block_rows).
template <FixedRotation F>
NTVARM_HOT_INLINE void carry(const Pair* e, AxisPair& u) {
  using namespace row_layout;
  const Pair tx = e[kOffset], ty = e[kOffset + 1], tz = e[kOffset + 2];
  const Pair lx = u.x - (ty * u.r - tz * u.q), ly = u.y - (tz * u.p - tx * u.r),
             lz = u.z - (tx * u.q - ty * u.p);
  const Pair c = e[kCos], s = e[kSin];
  if constexpr (F == FixedRotation::General) {
    // R^T = Rz^T P^T (x_turn_to_child).
    const Pair p11 = e[kTurn], p21 = e[kTurn + 1], p12 = e[kTurn + 2], p22 = e[kTurn + 3];
    const Pair wy = p11 * u.q + p21 * u.r, wz = p12 * u.q + p22 * u.r;
    const Pair vy = p11 * ly + p21 * lz, vz = p12 * ly + p22 * lz;
    const Pair wx = u.p, vx = lx;
    u.p = c * wx + s * wy;
    u.q = c * wy - s * wx;
    u.r = wz;
    u.x = c * vx + s * vy;
    u.y = c * vy - s * vx;
    u.z = vz;
  } else {
    const Pair wx = u.p, wy = u.q, wz = u.r;
    detail::to_child<F>(c, s, wx, wy, wz, u.p, u.q, u.r);
    detail::to_child<F>(c, s, lx, ly, lz, u.x, u.y, u.z);
  }
}

// carry<F> for link k's fixed rotation (one well-predicted branch per step: a model's links are the same
// every call).
NTVARM_HOT_INLINE void carry_through(const Pair* e, AxisPair& u) {
  FixedRotation rotation;
  std::memcpy(&rotation, e + row_layout::kRotation, sizeof rotation);
  switch (rotation) {
    case FixedRotation::Identity:
      return carry<FixedRotation::Identity>(e, u);
    case FixedRotation::QuarterTurnX:
      return carry<FixedRotation::QuarterTurnX>(e, u);
    case FixedRotation::MinusQuarterTurnX:
      return carry<FixedRotation::MinusQuarterTurnX>(e, u);
    case FixedRotation::General:
      return carry<FixedRotation::General>(e, u);
  }
}

// The ten entries of u^T Yb_k for both lanes, handed to store(column, value).
template <class Store>
NTVARM_HOT_INLINE void rows_of(const Pair* e, const AxisPair& u, Store store) {
  using namespace row_layout;
  const Pair* am = e + kA;
  const Pair* b = e + kB;
  const Pair a0 = e[kAcc], a1 = e[kAcc + 1], a2 = e[kAcc + 2];
  store(0, a0 * u.x + a1 * u.y + a2 * u.z);
  store(1, (am[1] * u.y + am[2] * u.z - am[0] * u.x) + (a1 * u.r - a2 * u.q));
  store(2, (am[3] * u.x + am[5] * u.z - am[4] * u.y) + (a2 * u.p - a0 * u.r));
  store(3, (am[6] * u.x + am[7] * u.y - am[8] * u.z) + (a0 * u.q - a1 * u.p));
  store(4, b[0] * u.p + b[1] * u.q - b[8] * u.r);
  store(5, b[3] * u.p + b[4] * u.q + b[5] * u.r);
  store(6, b[7] * u.q + b[8] * u.r - b[15] * u.p);
  store(7, b[9] * u.p + b[10] * u.q + b[11] * u.r);
  store(8, b[12] * u.p + b[13] * u.q + b[14] * u.r);
  store(9, b[15] * u.p - b[1] * u.q + b[17] * u.r);
}

// Entry c of joint k's own row in block k from link k's coefficients e: u = e_z, u_v = 0.
NTVARM_HOT_INLINE double own_row(const Pair* e, int c) {
  using namespace row_layout;
  switch (c) {
    case 0:
    case 3:
      return 0.0;
    case 1:
      return e[kAcc + 1][0];
    case 2:
      return -e[kAcc][0];
    case 4:
      return -e[kB + 8][0];
    default:
      return e[kB + 3 * (c - 4) + 2][0];
  }
}

// The axes of the first step of a pair of rows (j, j + 1) in link j + 1's frame (coefficients e): lane 0 is
// joint j's axis e_z carried through link j + 1, lane 1 joint j + 1's own axis e_z. carry<F> with
// u = (e_z, 0), its zero terms dropped: the lever is -t x e_z = (-t_y, t_x, 0).
NTVARM_HOT_INLINE AxisPair first_axes(const Pair* e) {
  using namespace row_layout;
  const Pair zero = both(0.0), one = both(1.0);
  const Pair lx = -e[kOffset + 1], ly = e[kOffset], c = e[kCos], s = e[kSin];
  AxisPair u;
  FixedRotation rotation;
  std::memcpy(&rotation, e + kRotation, sizeof rotation);
  switch (rotation) {
    case FixedRotation::Identity:  // R^T e_z = e_z
      u = {zero, zero, one, c * lx + s * ly, c * ly - s * lx, zero};
      break;
    case FixedRotation::QuarterTurnX:  // P^T (x, y, z) = (x, z, -y)
      u = {s, c, zero, c * lx, -(s * lx), -ly};
      break;
    case FixedRotation::MinusQuarterTurnX:  // P^T (x, y, z) = (x, -z, y)
      u = {-s, -c, zero, c * lx, -(s * lx), ly};
      break;
    case FixedRotation::General: {  // x_turn_to_child
      const Pair p11 = e[kTurn], p21 = e[kTurn + 1], p12 = e[kTurn + 2], p22 = e[kTurn + 3];
      const Pair vy = p11 * ly;
      u = {s * p21, c * p21, p22, c * lx + s * vy, c * vy - s * lx, p12 * ly};
      break;
    }
  }
  first_lane_only(u);
  return u;
}

// Rows j and j + 1 of Y, column by column: zeros in the blocks k < j (joints j and j + 1 do not support link
// k), then block j (joint j's own row; zero for joint j + 1), then the carried axes. With kLastRow (n odd,
// j + 2 = n - 1) the last row too, one entry per column beside each pair: it has no carried axes, only
// zeros and its own row in the last block.
template <bool kLastRow>
NTVARM_HOT_INLINE void x_turn_row_pair(const Pair* coefficients, std::size_t j, std::size_t n, double* y,
                                       Eigen::Index rows) {
  using namespace row_layout;
  const Pair zero = both(0.0);
  double* out = y + static_cast<Eigen::Index>(j);
  const auto store = [&](Pair v, double last) {
    std::memcpy(out, &v, sizeof v);
    if constexpr (kLastRow) out[2] = last;
    out += rows;
  };
  for (std::size_t k = 0; k < j; ++k) {
    for (int c = 0; c < 10; ++c) store(zero, 0.0);
  }
  const Pair* e = coefficients + kSize * j;
  for (int c = 0; c < 10; ++c) store(Pair{own_row(e, c), 0.0}, 0.0);
  e = coefficients + kSize * (j + 1);
  AxisPair u = first_axes(e);
  rows_of(e, u, [&](int, Pair v) { store(v, 0.0); });
  for (std::size_t k = j + 2; k < n; ++k) {
    e = coefficients + kSize * k;
    carry_through(e, u);
    if (kLastRow && k + 1 == n) {
      rows_of(e, u, [&](int c, Pair v) { store(v, own_row(e, c)); });
    } else {
      rows_of(e, u, [&](int, Pair v) { store(v, 0.0); });
    }
  }
}

// Y from the coefficients of every link (x_turn_row_coefficients). Kept out of line: inlined, it would
// make GCC stop inlining the forward pass's helpers into regressor.
#if defined(__GNUC__)
[[gnu::noinline]]
#endif
void x_turn_regressor(const Model& model, Data& data) {
  const std::size_t n = model.dof();
  const Eigen::Index rows = data.Y.rows();
  const Pair* const coefficients = reinterpret_cast<const Pair*>(data.row_coefficients.data());
  double* const y = data.Y.data();
  std::size_t j = 0;
  for (; j + 3 < n; j += 2) x_turn_row_pair<false>(coefficients, j, n, y, rows);
  if (j + 3 == n) {
    x_turn_row_pair<true>(coefficients, j, n, y, rows);
  } else if (j + 2 == n) {
    x_turn_row_pair<false>(coefficients, j, n, y, rows);
  } else if (n == 1) {
    double* out = y;
    for (int c = 0; c < 10; ++c, out += rows) *out = own_row(coefficients, c);
  }
}

}  // namespace

BodyRegressor body_regressor(const Vec6& m) {
  // Columns follow inertial_parameters(): [m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], h = m c, inertia
  // about the frame origin; I m = [I_o w + h x v ; m v - h x w].
  const Vec3 w = m.head<3>();
  const Vec3 v = m.tail<3>();
  BodyRegressor y = BodyRegressor::Zero();
  y.block<3, 1>(3, 0) = v;
  y.block<3, 3>(0, 1) = -skew(v);
  y.block<3, 3>(3, 1) = skew(w);
  y(0, 4) = w.x();
  y(0, 5) = w.y();
  y(1, 5) = w.x();
  y(1, 6) = w.y();
  y(0, 7) = w.z();
  y(2, 7) = w.x();
  y(1, 8) = w.z();
  y(2, 8) = w.y();
  y(2, 9) = w.z();
  return y;
}

const Eigen::MatrixXd& regressor(const Model& model, Data& data, const VectorRef& q, const VectorRef& qd,
                                 const VectorRef& qdd) {
  detail::check_size(model, q, "q");
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  detail::joint_sin_cos(model, data, q);
  if (detail::x_turn_chain(model)) {
    detail::x_turn_link_accelerations<true, Pair>(
        model, data, qd.data(), qdd.data(),
        [&](std::size_t k, Pair w0, Pair w1, Pair w2, Pair d0, Pair d1, Pair d2, Pair a0, Pair a1, Pair a2) {
          if (k == 0) {
            x_turn_row_coefficients<false>(model, data, k, w0, w1, w2, d0, d1, d2, a0, a1, a2);
          } else {
            x_turn_row_coefficients<true>(model, data, k, w0, w1, w2, d0, d1, d2, a0, a1, a2);
          }
        });
    x_turn_regressor(model, data);
    return data.Y;
  }
  detail::link_accelerations<true>(model, data, q, qd, qdd);
  const std::size_t n = model.dof();
  const Eigen::Index rows = data.Y.rows();
  // Row j, column block k (k >= j) of Y is S_j^T X*_(j<-k) Yb_k = u_j^T Yb_k with u_j = X_(k<-j) S_j
  // (Atkeson, An and Hollerbach, 1986): carry the joint axes outwards instead of ten force columns
  // inwards. Yb_k, the body regressor of link k, maps its parameters (m, h = m c, I about the origin) to the
  // force about the origin,
  //   f = m a + dw x h + w x (w x h),   n = I dw + w x (I w) + h x a,
  // which block_row contracts with u_j in closed form: no 6 x 10 matrix is formed. The axes of all
  // joints j <= k are kept as arrays over j, so each step is a vectorizable loop over j that writes
  // contiguous runs of Y's columns.
  // In a tree, only the joints that support link k (its ancestors) have non-zero rows in block k.
  const bool chain = model.is_chain();
  const Eigen::Index ld = data.axis_scratch.rows();
  const Mat3 no_rotation = Mat3::Identity();
  const Vec3 no_offset = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    double* const y = data.Y.data() + 10 * kk * rows;
    const Link& link = model.links[k];
    zero_rows_below(y, rows, kk + 1);
    const LinkMotion m = link_motion(data, k);
    const detail::JointKind kind = detail::joint_kind(link);
    double* u = data.axis_scratch.data();
    if (chain) {
      const FixedRotation rotation = detail::fixed_rotation(link, kind);
      // One pass over the ancestors' axes (carried in place), then the joint's own row.
      const Placement& x = data.parent_to_link[k];
      const Vec3& t = link.placement.translation;
      const double c = data.joint_cos(kk), s = data.joint_sin(kk);
      switch (rotation) {
        case FixedRotation::General:
          block_rows<Carry::General>(x.rotation, x.translation, c, s, m, kk, u, ld, y, rows);
          break;
        case FixedRotation::Identity:
          block_rows<Carry::Identity>(no_rotation, t, c, s, m, kk, u, ld, y, rows);
          break;
        case FixedRotation::QuarterTurnX:
          block_rows<Carry::QuarterTurnX>(no_rotation, t, c, s, m, kk, u, ld, y, rows);
          break;
        case FixedRotation::MinusQuarterTurnX:
          block_rows<Carry::MinusQuarterTurnX>(no_rotation, t, c, s, m, kk, u, ld, y, rows);
          break;
      }
    } else {
      u = detail::ancestor_axes(model, data, chain, k, 6);
    }
    const bool revolute = link.joint_type == JointType::Revolute;
    for (Eigen::Index c = 0; c < 3; ++c) {
      u[c * ld + kk] = revolute ? link.axis(c) : 0.0;
      u[(3 + c) * ld + kk] = revolute ? 0.0 : link.axis(c);
    }
    if (chain && kind == detail::JointKind::RevoluteZ) {
      own_z_axis_row(data.angular_velocity[k], data.angular_acceleration[k], data.origin_acceleration[k],
                     y + kk, rows);
    } else {
      // A chain's own row alone; a tree's ancestors' rows with it.
      const Eigen::Index first = chain ? kk : 0;
      block_rows<Carry::None>(no_rotation, no_offset, 0.0, 0.0, m, kk + 1 - first, u + first, ld, y + first,
                              rows);
    }
  }
  return data.Y;
}

}  // namespace ntvarm
