// The convex hull of a point set, with exact predicates (CGAL's Epick kernel): the affine
// dimension, the corners (extreme points) and, for a polygon or a solid, its faces. Everything is
// in a canonical form that depends on the point set only, not on its order or on how CGAL
// happened to triangulate it, so that sums over the hull (volume.hpp) are bit-reproducible.
//
// Used by the Steiner volume (volume.hpp) and by the fitter's preprocessing (paper Sec. V-B:
// containing the corners of conv(vertices) contains every vertex).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch {

/// A facet of a solid hull: a convex polygon of corners (indices into ConvexHull::corners),
/// counterclockwise seen from outside, starting at its smallest index.
struct HullFacet {
  std::vector<int> corners;
  std::vector<int> neighbour;  ///< the facet across the edge corners[i] -> corners[i + 1]
};

struct ConvexHull {
  int dimension = 0;  ///< affine dimension: 0 point, 1 segment, 2 polygon, 3 solid
  /// Extreme points, sorted lexicographically, no duplicates: a solid's vertices without points
  /// inside its facets or edges, a polygon's corners, a segment's two ends, or the one point.
  std::vector<Vec3> corners;
  /// dimension 2: the corners in boundary order, from the lexicographically smallest.
  std::vector<int> polygon;
  /// dimension 3: the facets, sorted by their corner lists.
  std::vector<HullFacet> facets;
};

/// Solids of at most this many distinct points are found by brute force over the planes through
/// three of them (convex_hull.cpp), larger ones by CGAL's quickhull; the result is the same.
inline constexpr std::size_t kSmallHullPoints = 12;

/// The hull of `points` (finite, at least one). The dimension and the combinatorics are exact
/// for the double inputs.
ConvexHull convexHull(std::span<const Vec3> points);

}  // namespace ssch
