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

std::vector<PointDistance> distancesTo(std::span<const Vec3> points,
                                       std::span<const Vec3> targets) {
  std::vector<PointDistance> d;
  d.reserve(targets.size());
  for (const Vec3& x : targets) d.push_back(pointDistance({points, 0.0}, x));
  return d;
}

/// Bounds are compared with this relative margin: it covers GJK's relative precision (1e-13) on
/// the distances and the rounding of the bounds.
constexpr double kMargin = 1e-12;

}  // namespace

RadiusNear::RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets)
    : RadiusNear(reference, targets, distancesTo(reference, targets)) {}

RadiusNear::RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets,
                       std::span<const PointDistance> at_reference)
    : reference_(reference.begin(), reference.end()), targets_(targets) {
  assert(at_reference.size() == targets.size());
  sorted_.reserve(targets.size());
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const PointDistance& pd = at_reference[j];
    sorted_.push_back(
        {pd.hull_distance, static_cast<std::uint32_t>(j), pd.count, pd.index, pd.weight});
  }
  // Decreasing distance; ties by index, so the order is deterministic.
  std::sort(sorted_.begin(), sorted_.end(), [](const Target& l, const Target& r) {
    return l.distance != r.distance ? l.distance > r.distance : l.index < r.index;
  });
}

double RadiusNear::operator()(std::span<const Vec3> points) const {
  assert(points.size() == reference_.size());
  double shift = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    shift = std::max(shift, (points[i] - reference_[i]).norm());
  }
  double radius = 0.0;
  for (const Target& t : sorted_) {
    const double hausdorff = t.distance + shift;
    if (hausdorff + kMargin * hausdorff < radius) break;
    const Vec3& x = targets_[t.index];
    if (t.count > 0) {
      Vec3 moved = Vec3::Zero();
      for (int k = 0; k < t.count; ++k) moved += t.weight[k] * points[t.point[k]];
      // The weights sum to 1 only up to rounding, so moved is off by rounding of the
      // coordinates' size, not of the distance's: the margin is relative to both.
      const double upper = (x - moved).norm();
      if (upper + kMargin * (upper + x.lpNorm<Eigen::Infinity>()) < radius) continue;
    }
    radius = std::max(radius, hullDistance(points, x));
  }
  return radius;
}

}  // namespace ssch::fit
