// Steiner's formula on the exact convex hull. See volume.hpp.
#include "ssch/volume.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ssch {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using HullMesh = CGAL::Surface_mesh<Point3>;

Vec3 toVec(const Point3& p) {
  return {p.x(), p.y(), p.z()};
}

// V, S, M of conv P; see volume.hpp for the lower-dimensional conventions.
struct HullMeasures {
  int dimension = 0;
  double volume = 0.0;
  double area = 0.0;
  double mean_curvature = 0.0;
};

HullMeasures segmentMeasures(const std::vector<Point3>& points) {
  // All points are exactly collinear: the hull is the segment between the extreme points of the
  // lexicographic order, which for collinear points is the order along the line.
  const auto [lo, hi] = std::minmax_element(points.begin(), points.end());
  HullMeasures m;
  m.dimension = 1;
  m.mean_curvature = std::numbers::pi * (toVec(*hi) - toVec(*lo)).norm();
  return m;
}

HullMeasures polygonMeasures(const std::vector<Point3>& points, const Vec3& normal) {
  // Dropping the coordinate of the normal's largest component is exact and, for exactly coplanar
  // points, maps their hull onto the hull of the projections; CGAL's 2D hull then orders it.
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3;
  const int v = (drop + 2) % 3;
  std::vector<Point2> projected;
  projected.reserve(points.size());
  for (const Point3& p : points) projected.emplace_back(p[u], p[v]);
  std::vector<Point2> hull2;
  CGAL::convex_hull_2(projected.begin(), projected.end(), std::back_inserter(hull2));

  // Lift the hull back (each projected point came from exactly one 3D point after deduplication).
  std::vector<Vec3> polygon;
  polygon.reserve(hull2.size());
  for (const Point2& q : hull2) {
    const auto it = std::find_if(points.begin(), points.end(),
                                 [&](const Point3& p) { return p[u] == q.x() && p[v] == q.y(); });
    polygon.push_back(toVec(*it));
  }
  Vec3 twice_area = Vec3::Zero();
  double perimeter = 0.0;
  const Vec3 origin = polygon[0];  // relative coordinates keep the cross products accurate
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    twice_area += (a - origin).cross(b - origin);
    perimeter += (b - a).norm();
  }
  HullMeasures m;
  m.dimension = 2;
  m.area = twice_area.norm();  // both sides: 2 x (|twice_area| / 2)
  m.mean_curvature = 0.5 * std::numbers::pi * perimeter;
  return m;
}

HullMeasures solidMeasures(const std::vector<Point3>& points) {
  HullMesh mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  Vec3 centre = Vec3::Zero();
  for (const auto vertex : mesh.vertices()) centre += toVec(mesh.point(vertex));
  centre /= static_cast<double>(mesh.number_of_vertices());

  HullMeasures m;
  m.dimension = 3;
  // One normal per face, used for every edge of the face: the normal of a sliver triangle is
  // dominated by rounding, but as long as each face has a single normal, the exterior angles
  // around a sliver still add up to the angle between its well-shaped neighbours, and M stays
  // continuous in the input.
  std::vector<Vec3> normal(mesh.number_of_faces());
  for (const auto f : mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (const auto vertex : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      p[k++] = toVec(mesh.point(vertex)) - centre;
    }
    const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    normal[f.idx()] = n;
    m.area += 0.5 * n.norm();
    m.volume += p[0].dot(n) / 6.0;
  }
  // M = 1/2 sum over edges of length x exterior dihedral angle. Edges between exactly coplanar
  // triangles (CGAL's exact predicate) bend by 0 and are skipped.
  for (const auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const auto g = mesh.opposite(h);
    const Point3& a = mesh.point(mesh.source(h));
    const Point3& b = mesh.point(mesh.target(h));
    if (CGAL::coplanar(a, b, mesh.point(mesh.target(mesh.next(h))),
                       mesh.point(mesh.target(mesh.next(g))))) {
      continue;
    }
    const Vec3& n1 = normal[mesh.face(h).idx()];
    const Vec3& n2 = normal[mesh.face(g).idx()];
    const double angle = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
    m.mean_curvature += 0.5 * (toVec(b) - toVec(a)).norm() * angle;
  }
  return m;
}

HullMeasures hullMeasures(std::span<const Vec3> input) {
  std::vector<Point3> points;
  points.reserve(input.size());
  for (const Vec3& p : input) points.emplace_back(p.x(), p.y(), p.z());
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() == 1) return {};

  // p1 farthest from p0 and p2 farthest from their line give a well-conditioned plane normal for
  // the projection of a flat hull; the dimension decisions themselves are exact predicates.
  const Point3& p0 = points[0];
  const Vec3 v0 = toVec(p0);
  const Point3& p1 = *std::max_element(points.begin(), points.end(), [&](auto& l, auto& r) {
    return (toVec(l) - v0).squaredNorm() < (toVec(r) - v0).squaredNorm();
  });
  const bool line = std::all_of(points.begin(), points.end(),
                                [&](const Point3& p) { return CGAL::collinear(p0, p1, p); });
  if (line) return segmentMeasures(points);
  const Vec3 axis = toVec(p1) - v0;
  const Point3& p2 = *std::max_element(points.begin(), points.end(), [&](auto& l, auto& r) {
    return axis.cross(toVec(l) - v0).squaredNorm() < axis.cross(toVec(r) - v0).squaredNorm();
  });
  const bool flat = std::all_of(points.begin(), points.end(),
                                [&](const Point3& p) { return CGAL::coplanar(p0, p1, p2, p); });
  if (flat) return polygonMeasures(points, axis.cross(toVec(p2) - v0));
  return solidMeasures(points);
}

}  // namespace

SschMeasures measure(const SschView& ssch) {
  const HullMeasures hull = hullMeasures(ssch.points);
  const double r = ssch.radius;
  SschMeasures m;
  m.dimension = hull.dimension;
  m.hull_volume = hull.volume;
  m.hull_area = hull.area;
  m.mean_curvature = hull.mean_curvature;
  m.volume = hull.volume +
             r * (hull.area + r * (hull.mean_curvature + r * (4.0 / 3.0) * std::numbers::pi));
  m.area = hull.area + r * (2.0 * hull.mean_curvature + r * 4.0 * std::numbers::pi);
  return m;
}

}  // namespace ssch
