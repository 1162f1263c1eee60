// The radius that makes an SSCH contain given points (paper eq. 33-34):
//
//   r >= d(p*_j, V(0; P))  for all j                                               (eq. 33)
//   <=> r >= max_j d(p*_j, V(0; P)),                                                (eq. 34)
//
// so for generating points P the smallest feasible radius is r(P) = max_j d(p*_j, conv P). The
// distances come from core's pointDistance (GJK, relative precision about 1e-13); the exact
// guarantee is established afterwards by validation.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "ssch/point_distance.hpp"
#include "ssch/ssch.hpp"

namespace ssch::fit {

/// d(x, conv P).
double hullDistance(std::span<const Vec3> points, const Vec3& x);

/// r(P) of eq. 34 over `targets`.
double enclosingRadius(std::span<const Vec3> points, std::span<const Vec3> targets);

/// The targets that last ended an enclosingRadiusBounded scan early, most recent first. Random
/// picks of one body's hull vertices tend to leave the same regions far from their hull, so one of
/// these usually exceeds the next pick's limit too. Measured on a smooth 45,000-corner body at
/// n = 4 (6,000 picks): a scan in index order from the last maximum read 7,200 targets per pick;
/// with these first, 1,200 (375 per early stop), and 98 % of the early stops were one of these.
class FarTargets {
 public:
  static constexpr int kCapacity = 16;
  std::span<const std::uint32_t> indices() const { return {index_.data(), size_}; }
  /// Puts `j` first; the oldest drops out when full.
  void remember(std::uint32_t j);

 private:
  std::array<std::uint32_t, kCapacity> index_{};
  std::size_t size_ = 0;
};

/// What enclosingRadiusBounded found.
struct BoundedRadius {
  double radius;  ///< r(P) if `complete`; else a distance > limit, so a lower bound on r(P)
  bool complete;  ///< every target was measured: `radius` is enclosingRadius's, bit for bit
};

/// r(P) of eq. 34, or, as soon as some distance exceeds `limit`, that distance. `far` is tried
/// first and learns the target that stopped the scan; it only changes how soon a scan stops.
BoundedRadius enclosingRadiusBounded(std::span<const Vec3> points, std::span<const Vec3> targets,
                                     double limit, FarTargets& far);

/// The distances of all targets to conv P as the SLP moves P, measured (pointDistance) only
/// where they can matter. After update(P, threshold), every target whose distance at P can be at
/// least `threshold` holds its exact PointDistance at P (measured), and every other an upper bound
/// on its distance in `hull_distance`, with the closest point's weights of an earlier P: those
/// still give a point of conv P, which RadiusNear's bounds need. A bound follows P by the smaller
/// of RadiusNear's two bounds (Hausdorff, and the closest point moved with its weights).
/// The SLP's LP keeps only the targets within about 2 sqrt(3) x the step of r(P); measuring all
/// of them at every step made a smooth 45,000-corner body's fit at n = 4 take 1.18 x the CPU.
class TargetDistances {
 public:
  explicit TargetDistances(std::span<const Vec3> targets);
  /// Moves to `points` (n points, the same n every call) and measures as above. Returns r(P) of
  /// eq. 34, bit for bit enclosingRadius's: the largest measured distance, and when none reaches
  /// `threshold`, every target is measured.
  double update(std::span<const Vec3> points, double threshold);
  /// Per target at the last update's P: exact if measured, else an upper bound (see above).
  std::span<const PointDistance> distances() const { return distances_; }
  bool measured(std::size_t j) const { return measured_[j] != 0; }

 private:
  void measure(std::size_t j);

  std::span<const Vec3> targets_;
  std::vector<Vec3> points_;  ///< P of the last update; empty before the first
  std::vector<PointDistance> distances_;
  std::vector<std::uint8_t> measured_;
};

/// The target distances at reference points P0, sorted by decreasing distance, for evaluating
/// r(P) at P near P0 quickly. Two upper bounds on d(x, conv P) let it skip a target whose bound
/// is below the running maximum, without its GJK:
///  - Hausdorff: conv P lies within max_i |p_i - p0_i| of conv P0, so
///    d(x, conv P) <= d(x, conv P0) + max_i |p_i - p0_i|. It falls with the sorted order, so the
///    scan stops at the first target below it.
///  - The moved closest point: x's closest point of conv P0 is sum_k w_k p0_k (barycentric), and
///    sum_k w_k p_k lies in conv P, so d(x, conv P) <= |x - sum_k w_k p_k|. Per target, and much
///    tighter on a smooth body, where thousands of targets lie within the Hausdorff margin of the
///    maximum (measured: the line search was 42 % of a 45,000-corner fit).
/// The target of the largest distance is never skipped, so the result is bit for bit the
/// largest hullDistance, as enclosingRadius gives it.
/// Only the kSorted largest distances are sorted; sorting all 45,000 targets of a smooth body took
/// 8 % of its fit. When the last sorted one's Hausdorff bound does not skip all the others at
/// once, they are scanned in no order, each skipped by its own bounds (on that body, in 49 % of
/// the line search's evaluations).
class RadiusNear {
 public:
  RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets);
  /// With the distances at P0 already known: pointDistance({reference, 0}, targets[j]) for each
  /// j, or in place of some an upper bound on d(p*_j, conv P0) with any convex weights of the
  /// points (TargetDistances::distances()); both bounds hold for those as well.
  RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets,
             std::span<const PointDistance> at_reference);
  double operator()(std::span<const Vec3> points) const;

 private:
  struct Target {
    double distance;                     ///< d(p*_j, conv P0), or an upper bound on it
    std::uint32_t index;                 ///< j, its place in the targets
    int count;                           ///< generating points of the closest point at P0
    std::array<std::uint32_t, 4> point;  ///< their indices
    std::array<double, 4> weight;        ///< and barycentric weights
  };
  static constexpr std::size_t kSorted = 1024;
  /// Scans `targets` for r(P) > `radius`, skipping by both bounds; stops at the first Hausdorff
  /// bound below the running maximum if `sorted` (by decreasing distance).
  double scan(std::span<const Target> targets, bool sorted, std::span<const Vec3> points,
              double shift, double radius) const;

  std::vector<Vec3> reference_;
  std::span<const Vec3> targets_;
  /// The kSorted largest distances, sorted by decreasing distance, then the rest in no order.
  std::vector<Target> targets_by_distance_;
};

}  // namespace ssch::fit
