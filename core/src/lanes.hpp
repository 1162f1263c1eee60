// Two doubles in one vector register, for the loops over point sets that dominate a real-time
// cycle (sweeps, support scans). GCC's vector extension: SSE2 on x86-64, the baseline every CI
// machine has, and lane-by-lane code elsewhere. Arithmetic with a double applies it to both lanes
// and each lane rounds exactly as the same scalar expression would, so results do not depend on
// which lane (or a scalar loop) computed them.
#pragma once

#include <cstddef>

namespace ssch::lanes {

using Pair = double __attribute__((vector_size(16)));

/// Coordinate `c` (0, 1, 2 = x, y, z) of the packed xyz points at p0 and p1.
inline Pair gather(const double* p0, const double* p1, int c) { return Pair{p0[c], p1[c]}; }

/// Lane by lane a > b ? a : b (one maxpd on x86-64, which is exactly that; GCC does not emit it
/// for the conditional itself because of NaN and signed-zero rules).
inline Pair max(Pair a, Pair b) {
#if defined(__SSE2__)
  return __builtin_ia32_maxpd(a, b);
#else
  return a > b ? a : b;
#endif
}

}  // namespace ssch::lanes
