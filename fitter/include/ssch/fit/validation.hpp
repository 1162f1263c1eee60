// Exact validation of a fitted SSCH (the promise of DESIGN.md: "A fitted body contains every
// vertex of its source mesh, checked exactly").
//
// A vertex x lies in V(r; P) iff d(x, conv P)^2 <= r^2. Every vertex is decided exactly, for the
// double coordinates and the double radius as stored in the model:
//  1. Certificate (CGAL interval arithmetic, Interval_nt with the FPU rounding protected): GJK's
//     closest-point weights w_k >= 0 give the point c = sum w_k p_k / sum w_k of conv P; if
//     |(sum w) x - sum w_k p_k|^2 <= r^2 (sum w)^2 holds for the whole interval, x is inside.
//     This decides nearly every vertex.
//  2. Otherwise the exact distance, in exact rationals (CGAL::Gmpq): the projection c of x onto
//     the affine hull of GJK's final simplex, accepted if its barycentric weights are >= 0 and
//     the optimality condition (x - c) . (p - c) <= 0 holds for every p in P (then c is the
//     closest point of conv P). Should that fail, the minimum over all affinely independent
//     subsets of P with at most four points of the projection with weights >= 0 (the closest
//     point lies in the relative interior of some face, where it is such a projection).
// A violation raises r to the smallest double rho with rho^2 >= d^2 for the farthest vertex.
//
// (CGAL::Polytope_distance_d is not used: it can loop on point sets with repeated points, and
// the fitted points may coincide.)
#pragma once

#include <cstddef>
#include <span>

#include "ssch/ssch.hpp"

namespace ssch::fit {

struct ValidationResult {
  std::size_t vertices = 0;         ///< vertices checked
  std::size_t violations = 0;       ///< vertices outside V(r; P), decided exactly
  std::size_t exact_decisions = 0;  ///< vertices the interval certificate could not decide
  /// How far r had to be raised: (smallest double >= the largest distance) - r; 0 if none.
  double max_excess = 0.0;
  /// The radius that contains every vertex: the input r without violations, otherwise the
  /// smallest double whose square is >= every vertex's squared distance to conv P.
  double radius = 0.0;
};

/// Checks every vertex against V(radius; points) exactly; see above. Does not modify anything.
ValidationResult validateExact(std::span<const Vec3> points, double radius,
                               std::span<const Vec3> vertices);

/// Exactly whether x lies in V(radius; points).
bool containsExactly(std::span<const Vec3> points, double radius, const Vec3& x);

}  // namespace ssch::fit
