#include "ssch/fit/hull_points.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "ssch/convex_hull.hpp"
#include "ssch/volume.hpp"

namespace ssch::fit {
namespace {

bool lexLess(const Vec3& a, const Vec3& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

std::vector<Vec3> sortedUnique(std::vector<Vec3> points) {
  std::sort(points.begin(), points.end(), lexLess);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

}  // namespace

BodyPoints prepareBody(std::span<const Vec3> vertices, const std::string& source, double rounding) {
  if (!(rounding >= 0.0)) throw std::invalid_argument("prepareBody: the rounding must be >= 0");
  if (vertices.empty()) throw InputError(source + ": the mesh has no vertices");
  for (const Vec3& p : vertices) {
    if (!p.allFinite()) throw InputError(source + ": a vertex is not finite");
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw InputError(source + ": a vertex coordinate exceeds 1e9 m (wrong unit?)");
    }
  }
  if (rounding > kMaxCoordinate) {
    throw InputError(source +
                     ": the file's numbers are too large for float: reading them may move a "
                     "vertex by more than 1e9 m");
  }
  BodyPoints body;
  body.rounding = rounding;
  body.vertices = sortedUnique({vertices.begin(), vertices.end()});
  if (body.vertices.size() == 1) {
    throw InputError(source + ": the mesh is degenerate (all its vertices are one point)");
  }
  ConvexHull hull = convexHull(body.vertices);
  body.dimension = hull.dimension;
  body.hull = std::move(hull.corners);
  if (body.dimension == 3) body.hull_volume = measure({body.hull, 0.0}).hull_volume;
  return body;
}

}  // namespace ssch::fit
