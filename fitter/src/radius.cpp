#include "ssch/fit/radius.hpp"

#include <algorithm>
#include <cassert>

#include "ssch/point_distance.hpp"

namespace ssch::fit {

double hullDistance(std::span<const Vec3> points, const Vec3& x) {
  return pointDistance({points, 0.0}, x).hull_distance;
}

double enclosingRadius(std::span<const Vec3> points, std::span<const Vec3> targets) {
  double radius = 0.0;
  for (const Vec3& x : targets) radius = std::max(radius, hullDistance(points, x));
  return radius;
}

double enclosingRadiusBounded(std::span<const Vec3> points, std::span<const Vec3> targets,
                              double limit, std::size_t& start) {
  const std::size_t m = targets.size();
  if (m == 0) return 0.0;
  if (start >= m) start = 0;
  double radius = 0.0;
  std::size_t best = start;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t j = start + k < m ? start + k : start + k - m;
    const double d = hullDistance(points, targets[j]);
    if (d > radius) {
      radius = d;
      best = j;
      if (radius > limit) break;
    }
  }
  start = best;
  return radius;
}

namespace {

std::vector<double> distancesTo(std::span<const Vec3> points, std::span<const Vec3> targets) {
  std::vector<double> d;
  d.reserve(targets.size());
  for (const Vec3& x : targets) d.push_back(hullDistance(points, x));
  return d;
}

}  // namespace

RadiusNear::RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets)
    : RadiusNear(reference, targets, distancesTo(reference, targets)) {}

RadiusNear::RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets,
                       std::span<const double> distances)
    : reference_(reference.begin(), reference.end()), targets_(targets) {
  assert(distances.size() == targets.size());
  sorted_.reserve(targets.size());
  for (std::size_t j = 0; j < targets.size(); ++j) {
    sorted_.push_back({distances[j], static_cast<std::uint32_t>(j)});
  }
  // Decreasing distance; ties by index, so the order is deterministic.
  std::sort(sorted_.begin(), sorted_.end(), [](const auto& l, const auto& r) {
    return l.first != r.first ? l.first > r.first : l.second < r.second;
  });
}

double RadiusNear::operator()(std::span<const Vec3> points) const {
  assert(points.size() == reference_.size());
  double shift = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    shift = std::max(shift, (points[i] - reference_[i]).norm());
  }
  double radius = 0.0;
  for (const auto& [d0, j] : sorted_) {
    // The margin covers GJK's relative precision (1e-13) on both distances.
    if (d0 + shift + 1e-12 * (d0 + shift) < radius) break;
    radius = std::max(radius, hullDistance(points, targets_[j]));
  }
  return radius;
}

}  // namespace ssch::fit
