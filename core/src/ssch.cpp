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

std::size_t supportIndex(std::span<const Vec3> points, const Vec3& direction) {
  // Two running maxima, one per lane of a lanes::Pair: lane 0 scans the even indices, lane 1 the
  // odd ones, each in ascending order and keeping its first maximum; the lanes are merged by value
  // and then by the lower index, so the result is exactly the single scan's. An odd last point
  // fills both lanes. (Scalar interleaved maxima measured slower than one scan; the vector lanes
  // halve the instructions per point.)
  using lanes::Pair;
  const std::size_t n = points.size();
  const double* xyz = points.data()->data();
  const double dx = direction.x(), dy = direction.y(), dz = direction.z();
  Pair best = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  Pair best_index = {0.0, 0.0};  // indices as doubles (exact below 2^53): one select for both
  Pair index = {0.0, 1.0};
  const auto scan = [&](std::size_t l0, std::size_t l1) {
    const Pair dot = lanes::gather(xyz, l0, l1, 0) * dx + lanes::gather(xyz, l0, l1, 1) * dy +
                     lanes::gather(xyz, l0, l1, 2) * dz;
    best_index = dot > best ? index : best_index;
    best = lanes::max(dot, best);
  };
  std::size_t l = 0;
  for (; l + 1 < n; l += 2) {
    scan(l, l + 1);
    index += 2.0;
  }
  if (l < n) {
    index[1] = index[0];
    scan(l, l);
  }
  const bool odd_wins = best[1] > best[0] || (best[1] == best[0] && best_index[1] < best_index[0]);
  return static_cast<std::size_t>(odd_wins ? best_index[1] : best_index[0]);
}

Vec3 supportPoint(const SschView& ssch, const Vec3& direction) {
  const Vec3& p = ssch.points[supportIndex(ssch.points, direction)];
  const double norm = direction.norm();
  return norm > 0.0 ? Vec3(p + direction * (ssch.radius / norm)) : p;
}

}  // namespace ssch
