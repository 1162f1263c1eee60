// Two doubles in one vector register, for the loops over point sets that dominate a real-time
// cycle (sweeps, support scans). GCC's vector extension: SSE2 on x86-64, the baseline every CI
// machine has, and lane-by-lane code elsewhere. Arithmetic with a double applies it to both lanes
// and each lane rounds exactly as the same scalar expression would, so results do not depend on
// which lane (or a scalar loop) computed them.
#pragma once

#include <cstddef>
#include <cstring>

namespace ssch::lanes {

using Pair = double __attribute__((vector_size(16)));

/// Coordinate `c` (0, 1, 2 = x, y, z) of the packed xyz points at p0 and p1.
inline Pair gather(const double* p0, const double* p1, int c) {
  return Pair{p0[c], p1[c]};
}

/// Lane by lane a > b ? a : b (one maxpd on x86-64, which is exactly that; GCC does not emit it
/// for the conditional itself because of NaN and signed-zero rules).
inline Pair max(Pair a, Pair b) {
#if defined(__SSE2__)
  return __builtin_ia32_maxpd(a, b);
#else
  return a > b ? a : b;
#endif
}

/// W consecutive packed xyz points at p (3 W doubles, any alignment) as coordinate vectors
/// (lane j = point j), for W = 2 (Pair) and W = 4 (32-byte vectors): three 16- or 32-byte loads
/// and shuffles instead of 3 W single loads and inserts. Pure data movement, so the lanes
/// hold exactly the coordinates a lane-by-lane gather would.
template <typename V, int W>
[[gnu::always_inline]] inline void loadPoints(const double* p, V& x, V& y, V& z) {
  if constexpr (W == 2) {
    Pair m0, m1, m2;  // (x0 y0) (z0 x1) (y1 z1)
    std::memcpy(&m0, p, sizeof m0);
    std::memcpy(&m1, p + 2, sizeof m1);
    std::memcpy(&m2, p + 4, sizeof m2);
    x = __builtin_shufflevector(m0, m1, 0, 3);
    y = __builtin_shufflevector(m0, m2, 1, 2);
    z = __builtin_shufflevector(m1, m2, 0, 3);
  } else {
    static_assert(W == 4);
    // Three 32-byte loads (x0 y0 z0 x1) (y1 z1 x2 y2) (z2 x3 y3 z3), then two blends and one
    // cross-half move give the pairs of points 0-1 and 2-3 laid out as for W = 2, one pair per
    // half (six 16-byte loads and three inserts before: a fifth of the instructions of a sweep
    // or support scan group, callgrind).
    V m0, m1, m2;
    std::memcpy(&m0, p, sizeof m0);
    std::memcpy(&m1, p + 4, sizeof m1);
    std::memcpy(&m2, p + 8, sizeof m2);
    const V a = __builtin_shufflevector(m0, m1, 0, 1, 6, 7);  // (x0 y0 x2 y2)
    const V b = __builtin_shufflevector(m0, m2, 2, 3, 4, 5);  // (z0 x1 z2 x3)
    const V c = __builtin_shufflevector(m1, m2, 0, 1, 6, 7);  // (y1 z1 y3 z3)
    x = __builtin_shufflevector(a, b, 0, 5, 2, 7);
    y = __builtin_shufflevector(a, c, 1, 4, 3, 6);
    z = __builtin_shufflevector(b, c, 0, 5, 2, 7);
  }
}

/// The inverse of loadPoints: stores the lanes as W consecutive packed xyz points at p.
template <typename V, int W>
[[gnu::always_inline]] inline void storePoints(double* p, V x, V y, V z) {
  if constexpr (W == 2) {
    const Pair m0 = __builtin_shufflevector(x, y, 0, 2);
    const Pair m1 = __builtin_shufflevector(z, x, 0, 3);
    const Pair m2 = __builtin_shufflevector(y, z, 1, 3);
    std::memcpy(p, &m0, sizeof m0);
    std::memcpy(p + 2, &m1, sizeof m1);
    std::memcpy(p + 4, &m2, sizeof m2);
  } else {
    static_assert(W == 4);
    const V a = __builtin_shufflevector(x, y, 0, 4, 2, 6);   // (x0 y0 x2 y2)
    const V b = __builtin_shufflevector(z, x, 0, 5, 2, 7);   // (z0 x1 z2 x3)
    const V c = __builtin_shufflevector(y, z, 1, 5, 3, 7);   // (y1 z1 y3 z3)
    const V m0 = __builtin_shufflevector(a, b, 0, 1, 4, 5);  // (x0 y0 z0 x1)
    const V m1 = __builtin_shufflevector(c, a, 0, 1, 6, 7);  // (y1 z1 x2 y2)
    const V m2 = __builtin_shufflevector(b, c, 2, 3, 6, 7);  // (z2 x3 y3 z3)
    std::memcpy(p, &m0, sizeof m0);
    std::memcpy(p + 4, &m1, sizeof m1);
    std::memcpy(p + 8, &m2, sizeof m2);
  }
}

/// out = v with neighbouring lanes swapped (lane j of out is lane j ^ 1 of v), W = 2 or 4.
/// (Results by reference: returning a 32-byte vector from a function without the AVX target
/// would change the ABI.)
template <typename V, int W>
[[gnu::always_inline]] inline void swapNeighbours(const V& v, V& out) {
  if constexpr (W == 2) {
    out = __builtin_shufflevector(v, v, 1, 0);
  } else {
    static_assert(W == 4);
    out = __builtin_shufflevector(v, v, 1, 0, 3, 2);
  }
}

/// out = v with its two halves swapped (lane j of out is lane j ^ 2 of v), for four lanes.
template <typename V>
[[gnu::always_inline]] inline void swapHalves(const V& v, V& out) {
  out = __builtin_shufflevector(v, v, 2, 3, 0, 1);
}

/// Interleaves the W lanes of a and b: lo = (a0 b0 a1 b1 ...), hi = the same of the upper halves,
/// so that (lo, hi) hold a0 b0 a1 b1 ... a(W-1) b(W-1) in order (outputs of two maps per point).
template <typename V, int W>
[[gnu::always_inline]] inline void interleave(V a, V b, V& lo, V& hi) {
  if constexpr (W == 2) {
    lo = __builtin_shufflevector(a, b, 0, 2);
    hi = __builtin_shufflevector(a, b, 1, 3);
  } else {
    static_assert(W == 4);
    lo = __builtin_shufflevector(a, b, 0, 4, 1, 5);
    hi = __builtin_shufflevector(a, b, 2, 6, 3, 7);
  }
}

}  // namespace ssch::lanes
