// Exact volume and surface area of an SSCH by Steiner's formula:
//   vol V(r; P) = V + S r + M r^2 + 4/3 pi r^3,
//   area        = S + 2 M r + 4 pi r^2,
// with V, S the volume and surface area of conv P and M = 1/2 sum over hull edges of length times
// exterior dihedral angle (the integral of mean curvature). Lower-dimensional hulls are the limits:
// a flat polygon has S = 2 x its area and M = pi/2 x its perimeter, a segment of length L has
// M = pi L, a point has V = S = M = 0.
#pragma once

#include "ssch/ssch.hpp"

namespace ssch {

struct SschMeasures {
  int dimension = 0;         ///< affine dimension of conv P: 0 point, 1 segment, 2 polygon, 3 solid
  double hull_volume = 0.0;  ///< V
  double hull_area = 0.0;    ///< S (for a polygon: both sides)
  double mean_curvature = 0.0;  ///< M
  double volume = 0.0;          ///< volume of V(r; P)
  double area = 0.0;            ///< surface area of V(r; P)
};

/// Measures of the SSCH. The convex hull is computed with CGAL's exact predicates, so the
/// dimension and the combinatorics are exact for the double inputs; the measures are then
/// evaluated in double precision.
SschMeasures measure(const SschView& ssch);

/// Steiner's formula V + S r + M r^2 + 4/3 pi r^3 from the measures of conv P (`hull`'s
/// hull_volume, hull_area, mean_curvature; the other fields are ignored), e.g. to evaluate many
/// radii for one hull. measure() computes its volume with it: the same operations, the same
/// double. Nondecreasing in r >= 0.
double steinerVolume(const SschMeasures& hull, double r);

inline double volume(const SschView& ssch) {
  return measure(ssch).volume;
}
inline double surfaceArea(const SschView& ssch) {
  return measure(ssch).area;
}

}  // namespace ssch
