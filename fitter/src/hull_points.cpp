#include "ssch/fit/hull_points.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <iterator>
#include <utility>

#include "ssch/volume.hpp"

namespace ssch::fit {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using HullMesh = CGAL::Surface_mesh<Point3>;

Vec3 toVec(const Point3& p) {
  return {p.x(), p.y(), p.z()};
}

bool lexLess(const Vec3& a, const Vec3& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

std::vector<Vec3> sortedUnique(std::vector<Vec3> points) {
  std::sort(points.begin(), points.end(), lexLess);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

// Corners of the 2D hull of exactly coplanar points. Dropping the coordinate of the plane
// normal's largest component maps the plane affinely and one-to-one onto a coordinate plane, so
// the hull corners of the projections are the projections of the hull corners; CGAL's 2D hull
// (exact predicates) reports corners only, no points inside edges.
std::vector<Vec3> polygonCorners(const std::vector<Point3>& points, const Vec3& normal) {
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3;
  const int v = (drop + 2) % 3;
  std::vector<std::pair<Point2, std::size_t>> projected;
  projected.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    projected.push_back({Point2(points[i][u], points[i][v]), i});
  }
  std::sort(projected.begin(), projected.end(),
            [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<Point2> plain;
  plain.reserve(projected.size());
  for (const auto& entry : projected) plain.push_back(entry.first);
  std::vector<Point2> corners;
  CGAL::convex_hull_2(plain.begin(), plain.end(), std::back_inserter(corners));
  std::vector<Vec3> out;
  out.reserve(corners.size());
  for (const Point2& q : corners) {
    const auto it =
        std::lower_bound(projected.begin(), projected.end(), q,
                         [](const auto& entry, const Point2& p) { return entry.first < p; });
    out.push_back(toVec(points[it->second]));
  }
  return out;
}

// Vertices of the 3D hull that are corners of the polytope. convex_hull_3 may keep points that
// lie inside a facet or an edge of the true polytope (added before the points that later made
// them coplanar). A hull vertex is a corner iff at least three of its edges are true edges, i.e.
// separate triangles that are not coplanar (exact predicate): inside a facet there are none,
// inside an edge of the polytope two.
std::vector<Vec3> solidCorners(const std::vector<Point3>& points) {
  HullMesh mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  std::vector<int> sharp(mesh.number_of_vertices(), 0);
  for (const auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const auto g = mesh.opposite(h);
    const auto a = mesh.source(h);
    const auto b = mesh.target(h);
    if (CGAL::coplanar(mesh.point(a), mesh.point(b), mesh.point(mesh.target(mesh.next(h))),
                       mesh.point(mesh.target(mesh.next(g))))) {
      continue;
    }
    ++sharp[a.idx()];
    ++sharp[b.idx()];
  }
  std::vector<Vec3> out;
  for (const auto vertex : mesh.vertices()) {
    if (sharp[vertex.idx()] >= 3) out.push_back(toVec(mesh.point(vertex)));
  }
  return out;
}

struct Extremes {
  int dimension = 0;
  std::vector<Vec3> points;
};

Extremes extremes(const std::vector<Vec3>& distinct) {
  if (distinct.size() <= 1) return {0, distinct};
  std::vector<Point3> points;
  points.reserve(distinct.size());
  for (const Vec3& p : distinct) points.emplace_back(p.x(), p.y(), p.z());

  // The dimension is decided by exact predicates; the choice of p1 and p2 (far from p0 and from
  // the line p0 p1) only keeps the projection of a flat hull well conditioned.
  const Point3& p0 = points.front();
  const Vec3 v0 = distinct.front();
  std::size_t i1 = 0;
  for (std::size_t i = 1; i < distinct.size(); ++i) {
    if ((distinct[i] - v0).squaredNorm() > (distinct[i1] - v0).squaredNorm()) i1 = i;
  }
  const Point3& p1 = points[i1];
  const bool line = std::all_of(points.begin(), points.end(),
                                [&](const Point3& p) { return CGAL::collinear(p0, p1, p); });
  if (line) {
    // Exactly collinear points are ordered along their line by the lexicographic order.
    return {1, {distinct.front(), distinct.back()}};
  }
  const Vec3 axis = distinct[i1] - v0;
  std::size_t i2 = 0;
  for (std::size_t i = 1; i < distinct.size(); ++i) {
    if (axis.cross(distinct[i] - v0).squaredNorm() > axis.cross(distinct[i2] - v0).squaredNorm()) {
      i2 = i;
    }
  }
  const Point3& p2 = points[i2];
  const bool flat = std::all_of(points.begin(), points.end(),
                                [&](const Point3& p) { return CGAL::coplanar(p0, p1, p2, p); });
  if (flat) return {2, polygonCorners(points, axis.cross(distinct[i2] - v0))};
  return {3, solidCorners(points)};
}

}  // namespace

std::vector<Vec3> extremePoints(std::span<const Vec3> points) {
  std::vector<Vec3> out = extremes(sortedUnique({points.begin(), points.end()})).points;
  std::sort(out.begin(), out.end(), lexLess);
  return out;
}

BodyPoints prepareBody(std::span<const Vec3> vertices, const std::string& source) {
  if (vertices.empty()) throw InputError(source + ": the mesh has no vertices");
  for (const Vec3& p : vertices) {
    if (!p.allFinite()) throw InputError(source + ": a vertex is not finite");
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw InputError(source + ": a vertex coordinate exceeds 1e9 m (wrong unit?)");
    }
  }
  BodyPoints body;
  body.vertices = sortedUnique({vertices.begin(), vertices.end()});
  if (body.vertices.size() == 1) {
    throw InputError(source + ": the mesh is degenerate (all " + std::to_string(vertices.size()) +
                     " vertices are the same point)");
  }
  Extremes e = extremes(body.vertices);
  body.dimension = e.dimension;
  body.hull = std::move(e.points);
  std::sort(body.hull.begin(), body.hull.end(), lexLess);
  if (body.dimension == 3) body.hull_volume = measure({body.hull, 0.0}).hull_volume;
  return body;
}

}  // namespace ssch::fit
