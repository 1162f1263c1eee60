// The radius that makes an SSCH contain given points (paper eq. 33-34):
//
//   r >= d(p*_j, V(0; P))  for all j                                               (eq. 33)
//   <=> r >= max_j d(p*_j, V(0; P)),                                                (eq. 34)
//
// so for generating points P the smallest feasible radius is r(P) = max_j d(p*_j, conv P). The
// distances come from core's pointDistance (GJK, relative precision about 1e-13); the exact
// guarantee is established afterwards by validation.hpp.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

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
/// r(P) at P near P0 quickly: conv P lies within max_i |p_i - p0_i| of conv P0 (Hausdorff), so
/// d(x, conv P) <= d(x, conv P0) + max_i |p_i - p0_i|, and targets whose bound cannot reach the
/// running maximum are skipped. The result equals enclosingRadius up to GJK precision.
class RadiusNear {
 public:
  RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets);
  /// With the distances d(p*_j, conv P0) already known (one per target).
  RadiusNear(std::span<const Vec3> reference, std::span<const Vec3> targets,
             std::span<const double> distances);
  double operator()(std::span<const Vec3> points) const;

 private:
  std::vector<Vec3> reference_;
  std::span<const Vec3> targets_;
  std::vector<std::pair<double, std::uint32_t>> sorted_;  ///< (d(p*_j, conv P0), j), decreasing
};

}  // namespace ssch::fit
