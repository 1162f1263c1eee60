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

void FarTargets::remember(std::uint32_t j) {
  const auto first = index_.begin();
  const auto end = first + static_cast<std::ptrdiff_t>(size_);
  auto slot = std::find(first, end, j);  // j's place, or else a free slot, or else the oldest
  if (slot == end && size_ < index_.size()) ++size_;
  if (slot == index_.end()) --slot;
  std::rotate(first, slot, slot + 1);
  index_[0] = j;
}

BoundedRadius enclosingRadiusBounded(std::span<const Vec3> points, std::span<const Vec3> targets,
                                     double limit, FarTargets& far) {
  for (const std::uint32_t j : far.indices()) {
    const double d = hullDistance(points, targets[j]);
    if (d > limit) {
      far.remember(j);
      return {d, false};
    }
  }
  // The probes are measured again here: the max over every target is then enclosingRadius's.
  double radius = 0.0;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    radius = std::max(radius, hullDistance(points, targets[j]));
    if (radius > limit) {
      far.remember(static_cast<std::uint32_t>(j));
      return {radius, false};
    }
  }
  return {radius, true};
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

/// max_i |a_i - b_i|: conv A lies within it of conv B (Hausdorff).
double largestShift(std::span<const Vec3> a, std::span<const Vec3> b) {
  double shift = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) shift = std::max(shift, (a[i] - b[i]).norm());
  return shift;
}

/// A distance's upper bound is below the running maximum, by more than the margin.
bool below(double bound, double radius) {
  return bound + kMargin * bound < radius;
}

/// |x - sum_k w_k p_k| over k < count, an upper bound on d(x, conv P) for convex weights w of
/// any P's closest point, raised by the margin. The weights sum to 1 only up to rounding, so the
/// moved point is off by rounding of the coordinates' size, not of the distance's: the margin is
/// relative to both.
double movedClosestBound(int count, const std::array<std::uint32_t, 4>& index,
                         const std::array<double, 4>& weight, std::span<const Vec3> points,
                         const Vec3& x) {
  Vec3 moved = Vec3::Zero();
  for (int k = 0; k < count; ++k) moved += weight[k] * points[index[k]];
  const double upper = (x - moved).norm();
  return upper + kMargin * (upper + x.lpNorm<Eigen::Infinity>());
}

}  // namespace

TargetDistances::TargetDistances(std::span<const Vec3> targets)
    : targets_(targets), distances_(targets.size()), measured_(targets.size(), 0) {}

void TargetDistances::measure(std::size_t j) {
  distances_[j] = pointDistance({points_, 0.0}, targets_[j]);
  measured_[j] = 1;
}

double TargetDistances::update(std::span<const Vec3> points, double threshold) {
  const bool first = points_.empty();
  assert(first || points.size() == points_.size());
  const double shift = first ? 0.0 : largestShift(points, points_);
  points_.assign(points.begin(), points.end());
  const std::size_t m = targets_.size();
  double radius = 0.0;  // the largest measured distance
  for (std::size_t j = 0; j < m; ++j) {
    PointDistance& pd = distances_[j];
    if (first) {
      measure(j);
    } else if (shift > 0.0) {  // the last P's distances and bounds become bounds at this P
      measured_[j] = 0;
      double bound = pd.hull_distance + shift;
      bound += kMargin * bound;
      if (pd.count > 0) {
        bound =
            std::min(bound, movedClosestBound(pd.count, pd.index, pd.weight, points, targets_[j]));
      }
      pd.hull_distance = bound;
    }
    if (!measured_[j] && !below(pd.hull_distance, threshold)) measure(j);
    if (measured_[j]) radius = std::max(radius, pd.hull_distance);
  }
  // Every bound left is below the threshold; if the largest distance is not, it is r(P).
  if (radius < threshold) {
    for (std::size_t j = 0; j < m; ++j) {
      if (!measured_[j]) {
        measure(j);
        radius = std::max(radius, distances_[j].hull_distance);
      }
    }
  }
  return radius;
}

RadiusNear::RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets)
    : RadiusNear(reference, targets, distancesTo(reference, targets)) {}

RadiusNear::RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets,
                       std::span<const PointDistance> at_reference)
    : reference_(reference.begin(), reference.end()), targets_(targets) {
  assert(at_reference.size() == targets.size());
  targets_by_distance_.reserve(targets.size());
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const PointDistance& pd = at_reference[j];
    targets_by_distance_.push_back(
        {pd.hull_distance, static_cast<std::uint32_t>(j), pd.count, pd.index, pd.weight});
  }
  // Decreasing distance; ties by index, so the order is deterministic.
  auto decreasing = [](const Target& l, const Target& r) {
    return l.distance != r.distance ? l.distance > r.distance : l.index < r.index;
  };
  const auto first = targets_by_distance_.begin();
  const auto sorted_end =
      first + static_cast<std::ptrdiff_t>(std::min(kSorted, targets_by_distance_.size()));
  std::nth_element(first, sorted_end, targets_by_distance_.end(), decreasing);
  std::sort(first, sorted_end, decreasing);
}

double RadiusNear::operator()(std::span<const Vec3> points) const {
  assert(points.size() == reference_.size());
  const double shift = largestShift(points, reference_);
  const std::span<const Target> all(targets_by_distance_);
  const std::size_t sorted = std::min(kSorted, all.size());
  double radius = scan(all.first(sorted), true, points, shift, 0.0);
  // The others' distances are at most the last sorted one's, so one Hausdorff bound skips them
  // all; it does unless the points moved far.
  if (sorted < all.size() && !below(all[sorted - 1].distance + shift, radius)) {
    radius = scan(all.subspan(sorted), false, points, shift, radius);
  }
  return radius;
}

double RadiusNear::scan(std::span<const Target> targets, bool sorted, std::span<const Vec3> points,
                        double shift, double radius) const {
  for (const Target& t : targets) {
    if (below(t.distance + shift, radius)) {
      if (sorted) break;  // and so are all after it
      continue;
    }
    const Vec3& x = targets_[t.index];
    if (t.count > 0 && movedClosestBound(t.count, t.point, t.weight, points, x) < radius) continue;
    radius = std::max(radius, hullDistance(points, x));
  }
  return radius;
}

}  // namespace ssch::fit
