// URDF primitives (box, cylinder, sphere) as point sets whose convex hull CONTAINS the primitive,
// so a body fitted to the points contains the geometry the user gave, not only a tessellation
// of it. An inscribed tessellation (vertices on the surface) would miss the parts of the curved
// surface between its vertices; these are circumscribed instead:
//   box       its 8 corners (exact);
//   cylinder  a regular N-gon prism whose side faces touch the cylinder: circumradius
//             R / cos(pi / N), caps at +-L/2; N is the smallest >= 8 with a relative radial
//             excess 1 / cos(pi / N) - 1 <= tolerance;
//   sphere    a subdivided icosahedron whose hull's smallest face distance from the centre
//             (computed on the hull of the unit tessellation) is scaled to R; the subdivision
//             level is the smallest whose relative excess (1 / that distance - 1) <= tolerance.
// Radii carry a margin of kPrimitiveMargin (relative) that covers the rounding of the vertex
// coordinates, so the containment holds for the exact hull of the double vertices (the test
// checks it with CGAL's exact kernel).
// All primitives are centred at the element frame's origin; the cylinder's axis is z (URDF).
#pragma once

#include <vector>

#include "ssch/ssch.hpp"

namespace ssch::fit {

/// Default bound on how far a tessellation may stick out, relative to the primitive's radius.
inline constexpr double kPrimitiveTolerance = 2e-3;
/// Relative outward margin for rounding (far above the ~1e-15 rounding of the constructions).
inline constexpr double kPrimitiveMargin = 1e-12;

/// The 8 corners of a box with full side lengths `size`.
std::vector<Vec3> boxVertices(const Vec3& size);

/// 2N vertices of a prism containing the cylinder of `radius` and `length` along z.
std::vector<Vec3> cylinderVertices(double radius, double length,
                                   double tolerance = kPrimitiveTolerance);

/// Vertices of a polyhedron containing the ball of `radius`.
std::vector<Vec3> sphereVertices(double radius, double tolerance = kPrimitiveTolerance);

}  // namespace ssch::fit
