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
  // Four independent running maxima break the compare-and-keep dependency chain of one maximum
  // (the support search is most of GJK's time). Each lane keeps its first maximum, and lanes are
  // merged by value, then by index, so the result is the lowest index of all maxima, as with a
  // single scan.
  const std::size_t n = points.size();
  std::size_t best[4] = {0, 0, 0, 0};
  double best_dot[4];
  const std::size_t lanes = n < 4 ? n : 4;
  for (std::size_t k = 0; k < lanes; ++k) {
    best[k] = k;
    best_dot[k] = points[k].dot(direction);
  }
  std::size_t i = lanes;
  for (; i + 4 <= n; i += 4) {
    for (std::size_t k = 0; k < 4; ++k) {
      const double dot = points[i + k].dot(direction);
      if (dot > best_dot[k]) {
        best_dot[k] = dot;
        best[k] = i + k;
      }
    }
  }
  for (; i < n; ++i) {
    const double dot = points[i].dot(direction);
    if (dot > best_dot[0]) {
      best_dot[0] = dot;
      best[0] = i;
    }
  }
  std::size_t result = best[0];
  double result_dot = best_dot[0];
  for (std::size_t k = 1; k < lanes; ++k) {
    if (best_dot[k] > result_dot || (best_dot[k] == result_dot && best[k] < result)) {
      result = best[k];
      result_dot = best_dot[k];
    }
  }
  return result;
}

Vec3 supportPoint(const SschView& ssch, const Vec3& direction) {
  const Vec3& p = ssch.points[supportIndex(ssch.points, direction)];
  const double norm = direction.norm();
  return norm > 0.0 ? Vec3(p + direction * (ssch.radius / norm)) : p;
}

}  // namespace ssch
