#include "ssch/ssch.hpp"

#include <cmath>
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
  // A single scan; four interleaved maxima measured slower here (1.16 vs 0.93 us per 32+32-point
  // GJK query), the compiler already overlaps the dot products of consecutive points.
  std::size_t best = 0;
  double best_dot = points[0].dot(direction);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double dot = points[i].dot(direction);
    if (dot > best_dot) {
      best_dot = dot;
      best = i;
    }
  }
  return best;
}

Vec3 supportPoint(const SschView& ssch, const Vec3& direction) {
  const Vec3& p = ssch.points[supportIndex(ssch.points, direction)];
  const double norm = direction.norm();
  return norm > 0.0 ? Vec3(p + direction * (ssch.radius / norm)) : p;
}

}  // namespace ssch
