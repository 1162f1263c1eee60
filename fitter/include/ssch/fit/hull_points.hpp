// Preprocessing of a body's vertices (paper Sec. V-B): the fitted SSCH is convex, so containing
// the extreme points of the vertices' convex hull contains every vertex, and only those points
// enter the optimisation. Every vertex is still validated at the end (validation.hpp).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "ssch/model.hpp"
#include "ssch/ssch.hpp"

namespace ssch::fit {

struct BodyPoints {
  /// The distinct vertices, sorted lexicographically: what the validation checks.
  std::vector<Vec3> vertices;
  /// The corners of conv(vertices) (core convex_hull.hpp), sorted lexicographically: the p*_j
  /// of eq. 33.
  std::vector<Vec3> hull;
  int dimension = 0;         ///< affine dimension of the vertices: 1 segment, 2 polygon, 3 solid
  double hull_volume = 0.0;  ///< volume of conv(vertices) (0 unless dimension 3)
  /// How far a vertex may lie from the point it stands for (the file's numbers, before a reader
  /// or a transform rounded them), in metres. The fit contains `vertices` exactly, then grows its
  /// radius by this, so it contains every point within `rounding` of them (fitter.hpp).
  double rounding = 0.0;
};

/// Coordinates beyond this are refused: they are not a robot in metres, and volumes of such
/// bodies would overflow.
inline constexpr double kMaxCoordinate = kMaxModelLength;

/// Deduplicates and reduces to the hull; `rounding` becomes BodyPoints::rounding. Throws
/// InputError starting with `source` when there are no vertices, a vertex is not finite or beyond
/// kMaxCoordinate, the rounding is beyond kMaxCoordinate (transforms in a file that undo each
/// other's huge scales), or all vertices are the same point. Throws std::invalid_argument for a
/// negative or NaN rounding.
BodyPoints prepareBody(std::span<const Vec3> vertices, const std::string& source,
                       double rounding = 0.0);

}  // namespace ssch::fit
