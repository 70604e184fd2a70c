#pragma once
// Small 2D helpers of the hot loops.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace fracmap::engine {

// |(x, y)|. std::hypot also guards against overflow beyond ~1e154 m, which
// no scene reaches, and was ~30 % of the fluid stage.
inline double length(double x, double y) { return std::sqrt(x * x + y * y); }

// The index after k around a polygon of n vertices: a compare, where
// (k + 1) % n is an integer division.
template <class I>
constexpr I next_around(I k, I n) {
  return k + 1 < n ? k + 1 : I{0};
}

// c ? a : b by masking bits, without a jump: GCC compiles some such
// ternaries on doubles to branches, which mispredict on data such as the
// signs of edge vectors.
inline double select(bool c, double a, double b) {
  const std::uint64_t m = std::uint64_t{0} - static_cast<std::uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & m) |
                               (std::bit_cast<std::uint64_t>(b) & ~m));
}

// atan2(y, x) to within 1.4e-10 rad (an approximation: std::atan2 is
// correctly rounded). atan(a) on [0, 1] is a * P(a^2), P of degree 10,
// fitted for least maximum error (Lawson iterations on 4,000 Chebyshev
// nodes); the octant symmetries give the rest, with std::atan2's signs of
// zero. About 2x faster than libm here, without jumps (select); it was a quarter of a
// coupled run (the pore volumes' sector angles). A sector's area is off by
// at most 7e-11 r^2: ~1e-9 of a typical pore, 3e-7 of the floored smallest.
inline double fast_atan2(double y, double x) {
  constexpr double c0 = 0.9999999966724616, c1 = -0.33333302089664607,
                   c2 = 0.19999129799752247, c3 = -0.1427443214986672,
                   c4 = 0.11028651252467901, c5 = -0.08713861105555143,
                   c6 = 0.06541380414788375, c7 = -0.042088139822614966,
                   c8 = 0.020467869423828722, c9 = -0.00639478616176211,
                   c10 = 0.0009375622063918926;
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  const double a = hi > 0.0 ? lo / hi : 0.0;
  const double s = a * a, s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  // Estrin's scheme: short dependency chains.
  const double q0 = (c0 + c1 * s) + (c2 + c3 * s) * s2;
  const double q1 = (c4 + c5 * s) + (c6 + c7 * s) * s2;
  const double q2 = (c8 + c9 * s) + c10 * s2;
  double r = a * (q0 + q1 * s4 + q2 * s8);
  r = select(ay > ax, 1.5707963267948966 - r, r);
  r = select(std::signbit(x), 3.141592653589793 - r, r);
  return std::copysign(r, y);
}

}  // namespace fracmap::engine
