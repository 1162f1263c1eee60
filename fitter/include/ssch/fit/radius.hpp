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

/// r(P) of eq. 34, or, as soon as some distance exceeds `limit`, that distance (a lower bound on
/// r(P) that is > limit). `start` is where the scan begins (it wraps around); on return it is the
/// index of the largest distance seen, a good start for the next, similar P.
double enclosingRadiusBounded(std::span<const Vec3> points, std::span<const Vec3> targets,
                              double limit, std::size_t& start);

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
class RadiusNear {
 public:
  RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets);
  /// With the distances at P0 already known: pointDistance({reference, 0}, targets[j]) for each j.
  RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets,
             std::span<const PointDistance> at_reference);
  double operator()(std::span<const Vec3> points) const;

 private:
  struct Target {
    double distance;                     ///< d(p*_j, conv P0)
    std::uint32_t index;                 ///< j, its place in the targets
    int count;                           ///< generating points of the closest point at P0
    std::array<std::uint32_t, 4> point;  ///< their indices
    std::array<double, 4> weight;        ///< and barycentric weights
  };
  std::vector<Vec3> reference_;
  std::span<const Vec3> targets_;
  std::vector<Target> sorted_;  ///< by decreasing distance
};

}  // namespace ssch::fit
