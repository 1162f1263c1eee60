// Exact-predicate convex hulls in canonical form. See convex_hull.hpp.
#include "ssch/convex_hull.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <iterator>
#include <utility>

namespace ssch {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using HullMesh = CGAL::Surface_mesh<Point3>;

Vec3 toVec(const Point3& p) {
  return {p.x(), p.y(), p.z()};
}

// The corners of the 2D hull of exactly coplanar points (sorted, distinct), in boundary order.
// Dropping the coordinate of the plane normal's largest component maps the plane affinely and
// one-to-one onto a coordinate plane, so the hull corners of the projections are the projections
// of the hull corners; CGAL's 2D hull reports corners only, from the smallest, counterclockwise.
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

// The facets of a 3D hull as convex polygons of their corners. CGAL triangulates the hull, and
// both its vertex order and its choice of diagonals inside coplanar facets follow heap addresses,
// so they change from run to run; sums over its triangles would change in their last bits.
struct Polytope {
  std::vector<Vec3> vertex;       ///< CGAL's hull vertices, sorted (the "rank" is the index)
  std::vector<HullFacet> facets;  ///< corners as ranks into `vertex`
};

// Triangles of the hull are merged across edges whose four points are coplanar (exact predicate)
// into facets; a facet's boundary is walked from its smallest vertex, and vertices exactly
// collinear with their neighbours on it (points CGAL kept on an edge) are dropped.
Polytope facetsOf(const std::vector<Point3>& points) {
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
    HullFacet facet;
    facet.corners = walked[w].first;
    for (const int g : walked[w].second) facet.neighbour.push_back(position[facet_of_group[g]]);
    out.facets.push_back(std::move(facet));
  }
  return out;
}

// facetsOf for at most kSmallHullPoints points, without CGAL's quickhull: every supporting plane
// through three of the points is found by brute force (its points are those exactly on it, the
// others all on one side), and its facet is gift-wrapped through its corners. The facets are the
// maximal coplanar point sets and their corners the extreme points of those sets, both fixed by
// the point set alone, so the result is facetsOf's, bit for bit (convex_hull_test compares the
// two on degenerate sets): on the SSCHs of a few points that the fitter measures thousands of
// times per body (volume.hpp), quickhull's set-up and its exact fallbacks on near-ties dominated.
// `points` are sorted and distinct, not all coplanar; a facet's corner indices are into them.
Polytope smallFacetsOf(const std::vector<Point3>& points) {
  const int m = static_cast<int>(points.size());
  struct Plane {
    std::uint32_t on = 0;  ///< the points on it, as bits
    int inner = -1;        ///< a point strictly inside
    std::vector<int> corners;
  };
  std::vector<Plane> planes;
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      for (int k = j + 1; k < m; ++k) {
        Plane plane;
        // i, j, k are on it; their orientation tests would be exact zeros, which the filter
        // cannot certify and leaves to exact arithmetic.
        plane.on = std::uint32_t{1} << i | std::uint32_t{1} << j | std::uint32_t{1} << k;
        // A facet is found from every non-collinear triple of its points: keep it once.
        if (std::any_of(planes.begin(), planes.end(),
                        [&](const Plane& p) { return (p.on & plane.on) == plane.on; })) {
          continue;
        }
        if (CGAL::collinear(points[i], points[j], points[k])) continue;
        bool positive = false;
        bool negative = false;
        for (int l = 0; l < m && !(positive && negative); ++l) {
          if (l == i || l == j || l == k) continue;
          switch (CGAL::orientation(points[i], points[j], points[k], points[l])) {
            case CGAL::ZERO:
              plane.on |= std::uint32_t{1} << l;
              break;
            case CGAL::POSITIVE:
              positive = true;
              plane.inner = l;
              break;
            default:
              negative = true;
              plane.inner = l;
          }
        }
        if (positive && negative) continue;  // not a supporting plane
        planes.push_back(std::move(plane));
      }
    }
  }
  // Gift wrapping from the smallest point on the plane (the lexicographic minimum of a point set
  // is a corner of its hull), counterclockwise seen from outside: the next corner t after c has
  // every other point x of the facet on its left, orientation(c, t, x, inner) negative; of points
  // collinear with c and t, the farthest from c.
  for (Plane& plane : planes) {
    const Point3& inner = points[plane.inner];
    const int start = std::countr_zero(plane.on);
    for (int c = start;;) {
      plane.corners.push_back(c);
      int t = -1;
      for (int x = 0; x < m; ++x) {
        if (x == c || !(plane.on >> x & 1)) continue;
        if (t < 0) {
          t = x;
          continue;
        }
        const CGAL::Orientation side = CGAL::orientation(points[c], points[t], points[x], inner);
        if (side == CGAL::POSITIVE ||
            (side == CGAL::ZERO &&
             CGAL::collinear_are_ordered_along_line(points[c], points[t], points[x]))) {
          t = x;
        }
      }
      c = t;
      if (c == start) break;
    }
  }
  // Facets in the order of their corner lists; the neighbour across the edge a -> b is the other
  // facet whose plane holds both a and b (only the two facets at an edge contain it).
  std::sort(planes.begin(), planes.end(),
            [](const Plane& l, const Plane& r) { return l.corners < r.corners; });
  Polytope out;
  for (const Point3& p : points) out.vertex.push_back(toVec(p));
  for (std::size_t f = 0; f < planes.size(); ++f) {
    HullFacet facet;
    facet.corners = planes[f].corners;
    const std::size_t n = facet.corners.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t edge =
          std::uint32_t{1} << facet.corners[i] | std::uint32_t{1} << facet.corners[(i + 1) % n];
      int across = -1;
      for (std::size_t g = 0; g < planes.size(); ++g) {
        if (g != f && (planes[g].on & edge) == edge) across = static_cast<int>(g);
      }
      facet.neighbour.push_back(across);
    }
    out.facets.push_back(std::move(facet));
  }
  return out;
}

ConvexHull solidHull(const std::vector<Point3>& points) {
  Polytope polytope = points.size() <= kSmallHullPoints ? smallFacetsOf(points) : facetsOf(points);
  // Keep the vertices that are corners of some facet (CGAL may keep points inside a facet or an
  // edge); ranks stay in the same order, so the canonical facet order is unchanged.
  std::vector<int> index(polytope.vertex.size(), -1);
  for (const HullFacet& facet : polytope.facets) {
    for (const int v : facet.corners) index[v] = 0;
  }
  ConvexHull hull;
  hull.dimension = 3;
  for (std::size_t v = 0; v < index.size(); ++v) {
    if (index[v] < 0) continue;
    index[v] = static_cast<int>(hull.corners.size());
    hull.corners.push_back(polytope.vertex[v]);
  }
  for (HullFacet& facet : polytope.facets) {
    for (int& v : facet.corners) v = index[v];
  }
  hull.facets = std::move(polytope.facets);
  return hull;
}

}  // namespace

ConvexHull convexHull(std::span<const Vec3> input) {
  std::vector<Point3> points;
  points.reserve(input.size());
  for (const Vec3& p : input) points.emplace_back(p.x(), p.y(), p.z());
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  ConvexHull hull;
  if (points.size() == 1) {
    hull.corners = {toVec(points[0])};
    return hull;
  }

  // p1 farthest from p0 and p2 farthest from their line give a well-conditioned plane normal for
  // the projection of a flat hull; the dimension decisions themselves are exact predicates.
  const Point3& p0 = points[0];
  const Vec3 v0 = toVec(p0);
  const Point3& p1 = *std::max_element(points.begin(), points.end(), [&](auto& l, auto& r) {
    return (toVec(l) - v0).squaredNorm() < (toVec(r) - v0).squaredNorm();
  });
  const bool line = std::all_of(points.begin(), points.end(),
                                [&](const Point3& p) { return CGAL::collinear(p0, p1, p); });
  if (line) {
    // Exactly collinear points are ordered along their line by the lexicographic order.
    hull.dimension = 1;
    hull.corners = {toVec(points.front()), toVec(points.back())};
    return hull;
  }
  const Vec3 axis = toVec(p1) - v0;
  const Point3& p2 = *std::max_element(points.begin(), points.end(), [&](auto& l, auto& r) {
    return axis.cross(toVec(l) - v0).squaredNorm() < axis.cross(toVec(r) - v0).squaredNorm();
  });
  const bool flat = std::all_of(points.begin(), points.end(),
                                [&](const Point3& p) { return CGAL::coplanar(p0, p1, p2, p); });
  if (!flat) return solidHull(points);

  hull.dimension = 2;
  const std::vector<Vec3> boundary = polygonCorners(points, axis.cross(toVec(p2) - v0));
  hull.corners = boundary;
  const auto lexLess = [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(hull.corners.begin(), hull.corners.end(), lexLess);
  for (const Vec3& p : boundary) {
    hull.polygon.push_back(
        static_cast<int>(std::lower_bound(hull.corners.begin(), hull.corners.end(), p, lexLess) -
                         hull.corners.begin()));
  }
  std::rotate(hull.polygon.begin(), std::min_element(hull.polygon.begin(), hull.polygon.end()),
              hull.polygon.end());
  return hull;
}

}  // namespace ssch
