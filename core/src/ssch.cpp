#include "ssch/ssch.hpp"

#include "lanes.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace ssch {

Ssch::Ssch(std::vector<Vec3> points, double radius, const std::string& context)
    : points_(std::move(points)), radius_(radius) {
  if (points_.empty()) {
    throw InputError(context + ": expected at least one generating point, got none");
  }
  if (!std::isfinite(radius_) || radius_ < 0.0) {
    std::ostringstream message;
    message << context << ": expected a finite radius >= 0, got " << radius_;
    throw InputError(message.str());
  }
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].allFinite()) {
      std::ostringstream message;
      message << context << ": point " << i << " has a non-finite coordinate";
      throw InputError(message.str());
    }
  }
}

namespace {

// Running maxima in the W lanes of vector type V: lane j scans the indices l with l = j mod W in
// ascending order and keeps its first maximum; the lanes are merged by value and then by the lower
// index, so the result is exactly the single scan's (largest dot product, lowest index on ties).
// The last, partial group repeats the last point in its spare lanes. Every lane evaluates
// (x dx + y dy) + z dz, so the choice does not depend on W or on the instruction set. (Scalar
// interleaved maxima measured slower than one scan; the vector lanes need about half the
// instructions per point with two lanes and a quarter with four.)
template <typename V, int W>
[[gnu::always_inline]] inline std::size_t scanSupport(const double* xyz, std::size_t n, double dx,
                                                      double dy, double dz) {
  if (n < W) {
    // Fewer points than lanes (the two-point volumes of the checker): the single scan itself, the
    // same expression per point, without the lanes' setup, partial group and merge.
    std::size_t best = 0;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < n; ++l) {
      const double dot = xyz[3 * l] * dx + xyz[3 * l + 1] * dy + xyz[3 * l + 2] * dz;
      if (dot > best_dot) {
        best_dot = dot;
        best = l;
      }
    }
    return best;
  }
  V best;
  V best_index;  // indices as doubles (exact below 2^53): one select for value and index
  V index;
  for (int j = 0; j < W; ++j) {
    best[j] = -std::numeric_limits<double>::infinity();
    best_index[j] = 0.0;
    index[j] = j;
  }
  const auto scan = [&](const V& x, const V& y, const V& z) {
    const V dot = x * dx + y * dy + z * dz;
    best_index = dot > best ? index : best_index;
    best = dot > best ? dot : best;
  };
  std::size_t l = 0;
  for (; l + W <= n; l += W) {
    V x, y, z;
    lanes::loadPoints<V, W>(xyz + 3 * l, x, y, z);
    scan(x, y, z);
    index += static_cast<double>(W);
  }
  if (l < n) {
    V x, y, z;
    for (int j = 0; j < W; ++j) {
      const std::size_t at = std::min(l + j, n - 1);
      index[j] = static_cast<double>(at);
      x[j] = xyz[3 * at];
      y[j] = xyz[3 * at + 1];
      z[j] = xyz[3 * at + 2];
    }
    scan(x, y, z);
  }
  // The lanes merged in registers (a scalar loop over them cost a fifth of a typical scan): the
  // largest value in every lane, then the lowest index among the lanes that hold it. Exact
  // comparisons, so this is the single scan's choice.
  const V none = V{} + std::numeric_limits<double>::infinity();
  V top = best;
  V other;
  if constexpr (W == 4) {
    lanes::swapHalves(top, other);
    top = other > top ? other : top;
  }
  lanes::swapNeighbours<V, W>(top, other);
  top = other > top ? other : top;
  V lowest = best == top ? best_index : none;
  if constexpr (W == 4) {
    lanes::swapHalves(lowest, other);
    lowest = other < lowest ? other : lowest;
  }
  lanes::swapNeighbours<V, W>(lowest, other);
  lowest = other < lowest ? other : lowest;
  return static_cast<std::size_t>(lowest[0]);
}

}  // namespace

namespace detail {

std::size_t supportIndexBaseline(std::span<const Vec3> points, const Vec3& direction) {
  return scanSupport<lanes::Pair, 2>(points.data()->data(), points.size(), direction.x(),
                                     direction.y(), direction.z());
}

SupportPair supportPairBaseline(std::span<const Vec3> points_a, std::span<const Vec3> points_b,
                                const Vec3& direction) {
  const double x = direction.x(), y = direction.y(), z = direction.z();
  return {scanSupport<lanes::Pair, 2>(points_a.data()->data(), points_a.size(), -x, -y, -z),
          scanSupport<lanes::Pair, 2>(points_b.data()->data(), points_b.size(), x, y, z)};
}

#if defined(__x86_64__)
// The same scan in four lanes, compiled for AVX2 (without FMA, so it rounds exactly as the
// baseline does); chosen at run time on CPUs that have it.
using Quad = double __attribute__((vector_size(32)));

__attribute__((target("avx2"))) std::size_t supportIndexAvx2(std::span<const Vec3> points,
                                                             const Vec3& direction) {
  return scanSupport<Quad, 4>(points.data()->data(), points.size(), direction.x(), direction.y(),
                              direction.z());
}

__attribute__((target("avx2"))) SupportPair supportPairAvx2(std::span<const Vec3> points_a,
                                                            std::span<const Vec3> points_b,
                                                            const Vec3& direction) {
  const double x = direction.x(), y = direction.y(), z = direction.z();
  return {scanSupport<Quad, 4>(points_a.data()->data(), points_a.size(), -x, -y, -z),
          scanSupport<Quad, 4>(points_b.data()->data(), points_b.size(), x, y, z)};
}
#else
std::size_t supportIndexAvx2(std::span<const Vec3> points, const Vec3& direction) {
  return supportIndexBaseline(points, direction);
}

SupportPair supportPairAvx2(std::span<const Vec3> points_a, std::span<const Vec3> points_b,
                            const Vec3& direction) {
  return supportPairBaseline(points_a, points_b, direction);
}
#endif

}  // namespace detail

Vec3 supportPoint(const SschView& ssch, const Vec3& direction) {
  const Vec3& p = ssch.points[supportIndex(ssch.points, direction)];
  const double norm = direction.norm();
  return norm > 0.0 ? Vec3(p + direction * (ssch.radius / norm)) : p;
}

}  // namespace ssch
