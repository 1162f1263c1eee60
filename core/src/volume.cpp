// Steiner's formula on the exact convex hull. See volume.hpp.
#include "ssch/volume.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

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

// The facets of a 3D hull as convex polygons of their corners, in a canonical form that depends on
// the point set only. CGAL triangulates the hull, and both its vertex order and its choice of
// diagonals inside coplanar facets follow heap addresses, so they change from run to run; sums
// over its triangles would change in their last bits with them.
struct Facet {
  std::vector<int> corners;    ///< counterclockwise from outside, from the smallest vertex rank
  std::vector<int> neighbour;  ///< facet across the edge corners[i] -> corners[i + 1]
};

struct Polytope {
  std::vector<Vec3> vertex;  ///< hull vertices, sorted lexicographically (the "rank" is the index)
  std::vector<Facet> facets;
};

// Triangles of the hull are merged across edges whose four points are coplanar (exact predicate)
// into facets; a facet's boundary is walked from its smallest vertex, and vertices exactly
// collinear with their neighbours on it (points CGAL kept on an edge) are dropped.
Polytope polytope(const std::vector<Point3>& points) {
  HullMesh mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  std::vector<HullMesh::Vertex_index> order(mesh.vertices().begin(), mesh.vertices().end());
  std::sort(order.begin(), order.end(),
            [&](auto l, auto r) { return mesh.point(l) < mesh.point(r); });
  Polytope out;
  std::vector<int> rank(mesh.number_of_vertices());
  for (const auto v : order) {
    rank[v.idx()] = static_cast<int>(out.vertex.size());
    out.vertex.push_back(toVec(mesh.point(v)));
  }

  // Union-find of triangles across flat edges.
  std::vector<int> group(mesh.number_of_faces());
  for (std::size_t f = 0; f < group.size(); ++f) group[f] = static_cast<int>(f);
  const auto find = [&](int f) {
    while (group[f] != f) f = group[f] = group[group[f]];
    return f;
  };
  const auto flat = [&](HullMesh::Halfedge_index h) {
    const auto g = mesh.opposite(h);
    return CGAL::coplanar(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                          mesh.point(mesh.target(mesh.next(h))),
                          mesh.point(mesh.target(mesh.next(g))));
  };
  for (const auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    if (!flat(h)) continue;
    const int a = find(static_cast<int>(mesh.face(h).idx()));
    const int b = find(static_cast<int>(mesh.face(mesh.opposite(h)).idx()));
    group[std::max(a, b)] = std::min(a, b);
  }

  // Boundary halfedges of each group: outgoing[rank] of a convex facet is unique per vertex.
  struct Boundary {
    int to;
    int across;  ///< group on the other side
  };
  std::vector<std::vector<std::pair<int, Boundary>>> boundary(group.size());  // by group
  for (const auto h : mesh.halfedges()) {
    const int own = find(static_cast<int>(mesh.face(h).idx()));
    const int across = find(static_cast<int>(mesh.face(mesh.opposite(h)).idx()));
    if (own == across) continue;
    boundary[own].push_back({rank[mesh.source(h).idx()], {rank[mesh.target(h).idx()], across}});
  }
  std::vector<int> facet_of_group(group.size(), -1);
  std::vector<std::pair<std::vector<int>, std::vector<int>>> walked;  // corners, groups across
  for (std::size_t g = 0; g < boundary.size(); ++g) {
    auto& edges = boundary[g];
    if (edges.empty()) continue;
    std::sort(edges.begin(), edges.end(),
              [](const auto& l, const auto& r) { return l.first < r.first; });
    const auto next = [&](int from) {
      return std::lower_bound(edges.begin(), edges.end(), from,
                              [](const auto& e, int v) { return e.first < v; })
          ->second;
    };
    std::vector<int> cycle;
    std::vector<int> across;
    for (int v = edges.front().first;;) {
      const Boundary step = next(v);
      cycle.push_back(v);
      across.push_back(step.across);
      v = step.to;
      if (v == edges.front().first) break;
    }
    const auto point = [&](int v) {
      const Vec3& p = out.vertex[v];
      return Point3(p.x(), p.y(), p.z());
    };
    // Corners only; the edge from a corner to the next keeps the group across its first part,
    // which is the same for every part of one polytope edge.
    std::vector<int> corners;
    std::vector<int> corner_across;
    const std::size_t n = cycle.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (CGAL::collinear(point(cycle[(i + n - 1) % n]), point(cycle[i]),
                          point(cycle[(i + 1) % n]))) {
        continue;
      }
      corners.push_back(cycle[i]);
      corner_across.push_back(across[i]);
    }
    const auto smallest = std::min_element(corners.begin(), corners.end()) - corners.begin();
    std::rotate(corners.begin(), corners.begin() + smallest, corners.end());
    std::rotate(corner_across.begin(), corner_across.begin() + smallest, corner_across.end());
    facet_of_group[g] = static_cast<int>(walked.size());
    walked.emplace_back(std::move(corners), std::move(corner_across));
  }
  // Facets in the order of their corner lists; neighbours renumbered to that order.
  std::vector<int> sorted(walked.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) sorted[i] = static_cast<int>(i);
  std::sort(sorted.begin(), sorted.end(),
            [&](int l, int r) { return walked[l].first < walked[r].first; });
  std::vector<int> position(walked.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) position[sorted[i]] = static_cast<int>(i);
  for (const int w : sorted) {
    Facet facet;
    facet.corners = walked[w].first;
    for (const int g : walked[w].second) facet.neighbour.push_back(position[facet_of_group[g]]);
    out.facets.push_back(std::move(facet));
  }
  return out;
}

HullMeasures solidMeasures(const std::vector<Point3>& points) {
  const Polytope hull = polytope(points);
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : hull.vertex) centre += v;
  centre /= static_cast<double>(hull.vertex.size());

  HullMeasures m;
  m.dimension = 3;
  // Twice the vector area of each facet, by a fan from its first corner (relative to the centre,
  // which keeps the cross products accurate); one normal per facet for all its edges.
  std::vector<Vec3> normal(hull.facets.size(), Vec3::Zero());
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const std::vector<int>& c = hull.facets[f].corners;
    const Vec3 p0 = hull.vertex[c[0]] - centre;
    for (std::size_t i = 1; i + 1 < c.size(); ++i) {
      normal[f] += (hull.vertex[c[i]] - centre - p0).cross(hull.vertex[c[i + 1]] - centre - p0);
    }
    m.area += 0.5 * normal[f].norm();
    m.volume += p0.dot(normal[f]) / 6.0;
  }
  // M = 1/2 sum over polytope edges of length x exterior dihedral angle; each edge once, from the
  // facet that lists it from its smaller end.
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const Facet& facet = hull.facets[f];
    const std::size_t n = facet.corners.size();
    for (std::size_t i = 0; i < n; ++i) {
      const int a = facet.corners[i];
      const int b = facet.corners[(i + 1) % n];
      if (a > b) continue;
      const Vec3& n1 = normal[f];
      const Vec3& n2 = normal[facet.neighbour[i]];
      const double angle = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
      m.mean_curvature += 0.5 * (hull.vertex[b] - hull.vertex[a]).norm() * angle;
    }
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
