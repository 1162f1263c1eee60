// The exact hull's corners and facets against what is known of simple shapes, and its canonical
// form: the same point set in another order gives the same hull, bit for bit.
#include "ssch/convex_hull.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "test_random.hpp"

namespace ssch {
namespace {

void expectSameHull(const ConvexHull& a, const ConvexHull& b) {
  ASSERT_EQ(a.dimension, b.dimension);
  ASSERT_EQ(a.corners.size(), b.corners.size());
  for (std::size_t i = 0; i < a.corners.size(); ++i) EXPECT_EQ(a.corners[i], b.corners[i]);
  EXPECT_EQ(a.polygon, b.polygon);
  ASSERT_EQ(a.facets.size(), b.facets.size());
  for (std::size_t f = 0; f < a.facets.size(); ++f) {
    EXPECT_EQ(a.facets[f].corners, b.facets[f].corners);
    EXPECT_EQ(a.facets[f].neighbour, b.facets[f].neighbour);
  }
}

TEST(ConvexHull, PointSegmentAndDuplicates) {
  const ConvexHull point = convexHull(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}});
  EXPECT_EQ(point.dimension, 0);
  ASSERT_EQ(point.corners.size(), 1u);
  const ConvexHull segment = convexHull(std::vector<Vec3>{{2, 2, 2}, {0, 0, 0}, {1, 1, 1}});
  EXPECT_EQ(segment.dimension, 1);
  ASSERT_EQ(segment.corners.size(), 2u);
  EXPECT_EQ(segment.corners[0], Vec3(0, 0, 0));
  EXPECT_EQ(segment.corners[1], Vec3(2, 2, 2));
}

TEST(ConvexHull, RectangleWithPointsOnItsEdgesAndInside) {
  // A tilted rectangle (u . v = 0) with its edge midpoints and its centre.
  const Vec3 o(1, 0, 0), u(-1, 1, 0), v(-0.5, -0.5, 1);
  std::vector<Vec3> points;
  for (double s : {0.0, 0.5, 1.0}) {
    for (double t : {0.0, 0.5, 1.0}) points.push_back(o + s * u + t * v);
  }
  const ConvexHull hull = convexHull(points);
  EXPECT_EQ(hull.dimension, 2);
  ASSERT_EQ(hull.corners.size(), 4u);
  ASSERT_EQ(hull.polygon.size(), 4u);
  EXPECT_EQ(hull.polygon[0], 0);  // from the smallest corner
  // Boundary order: consecutive corners are the sides |u| and |v| in turn, never the diagonal.
  for (int i = 0; i < 4; ++i) {
    const double edge =
        (hull.corners[hull.polygon[i]] - hull.corners[hull.polygon[(i + 1) % 4]]).norm();
    const double other =
        (hull.corners[hull.polygon[(i + 1) % 4]] - hull.corners[hull.polygon[(i + 2) % 4]]).norm();
    EXPECT_TRUE(std::abs(edge - u.norm()) < 1e-15 || std::abs(edge - v.norm()) < 1e-15) << edge;
    EXPECT_GT(std::abs(edge - other), 0.1);
  }
}

TEST(ConvexHull, CubeWithPointsOnFacesAndEdgesHasSixSquareFacets) {
  std::vector<Vec3> points;
  for (int i = 0; i < 27; ++i) points.emplace_back(i % 3 * 0.5, i / 3 % 3 * 0.5, i / 9 * 0.5);
  const ConvexHull hull = convexHull(points);
  EXPECT_EQ(hull.dimension, 3);
  ASSERT_EQ(hull.corners.size(), 8u);
  for (const Vec3& c : hull.corners) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(c[k] == 0.0 || c[k] == 1.0);
  }
  ASSERT_EQ(hull.facets.size(), 6u);
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const HullFacet& facet = hull.facets[f];
    ASSERT_EQ(facet.corners.size(), 4u);
    EXPECT_EQ(*std::min_element(facet.corners.begin(), facet.corners.end()), facet.corners[0]);
    // The four corners share one coordinate (a cube face) and the neighbours are mutual.
    int shared = 0;
    for (int k = 0; k < 3; ++k) {
      const double value = hull.corners[facet.corners[0]][k];
      shared += std::all_of(facet.corners.begin(), facet.corners.end(),
                            [&](int c) { return hull.corners[c][k] == value; });
    }
    EXPECT_EQ(shared, 1);
    for (std::size_t i = 0; i < 4; ++i) {
      const HullFacet& other = hull.facets[facet.neighbour[i]];
      const int a = facet.corners[i];
      const int b = facet.corners[(i + 1) % 4];
      bool found = false;
      for (std::size_t j = 0; j < 4; ++j) {
        if (other.corners[j] == b && other.corners[(j + 1) % 4] == a) {
          found = true;
          EXPECT_EQ(other.neighbour[j], static_cast<int>(f));
        }
      }
      EXPECT_TRUE(found) << "facet " << f << " edge " << i;
    }
  }
}

TEST(ConvexHull, TheSamePointsInAnyOrderGiveTheSameHull) {
  test::Random random(7);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Vec3> points;
    const int n = random.integer(4, 80);
    for (int i = 0; i < n; ++i) {
      Vec3 p = random.inBox(1.0);
      if (trial % 3 == 0) p = p.array().round() * 0.5;  // coplanar facets and repeated points
      if (trial % 3 == 1) p.z() = 0.25;                 // a polygon
      points.push_back(p);
    }
    const ConvexHull reference = convexHull(points);
    for (int shuffle = 0; shuffle < 4; ++shuffle) {
      for (std::size_t i = points.size() - 1; i > 0; --i) {
        std::swap(points[i], points[random.integer(0, static_cast<int>(i))]);
      }
      expectSameHull(convexHull(points), reference);
    }
  }
}

/// `count` points strictly inside conv `corners` (a solid), checked with exact predicates: inside
/// its corners' tetrahedron of largest volume, at weights that differ per point. None when one
/// is not (a solid thin only by the rounding of its coordinates has no double inside it there).
std::vector<Vec3> interiorPoints(const std::vector<Vec3>& corners, std::size_t count) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto cgal = [](const Vec3& p) { return Kernel::Point_3(p.x(), p.y(), p.z()); };
  const std::size_t m = corners.size();
  std::array<Vec3, 4> t;
  double largest = -1.0;
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t b = a + 1; b < m; ++b) {
      for (std::size_t c = b + 1; c < m; ++c) {
        for (std::size_t d = c + 1; d < m; ++d) {
          const double volume = std::abs((corners[b] - corners[a])
                                             .cross(corners[c] - corners[a])
                                             .dot(corners[d] - corners[a]));
          if (volume > largest) {
            largest = volume;
            t = {corners[a], corners[b], corners[c], corners[d]};
          }
        }
      }
    }
  }
  std::vector<Vec3> inside;
  for (std::size_t k = 0; inside.size() < count; ++k) {
    const double w[4] = {1.0 + static_cast<double>(k), 2.0, 3.0, 4.0};
    const double sum = w[0] + w[1] + w[2] + w[3];
    const Vec3 q = (w[0] * t[0] + w[1] * t[1] + w[2] * t[2] + w[3] * t[3]) / sum;
    // Strictly inside: on the same side of each face as the opposite corner.
    for (int f = 0; f < 4; ++f) {
      const auto face = [&](const Vec3& x) {
        return CGAL::orientation(cgal(t[(f + 1) % 4]), cgal(t[(f + 2) % 4]), cgal(t[(f + 3) % 4]),
                                 cgal(x));
      };
      if (face(q) != face(t[f])) return {};
    }
    inside.push_back(q);
  }
  return inside;
}

// Solids of at most kSmallHullPoints points take the brute-force path, larger ones CGAL's
// quickhull; points strictly inside change no hull, so padding a small set with them past the
// threshold must give the same hull, bit for bit. The sets are the degenerate ones the fitter
// makes: coplanar facets and collinear edge points (grid points), corners of a box with copies,
// points on a segment or a rectangle moved by a central-difference step, and random points.
TEST(ConvexHull, SmallSolidsGiveQuickhullsHull) {
  test::Random random(11);
  std::array<int, 5> compared{};
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = random.integer(4, static_cast<int>(kSmallHullPoints));
    std::vector<Vec3> points;
    const int kind = trial % 5;
    const Vec3 base = random.inBox(1.0);
    const Vec3 u = random.inBox(1.0);
    const Vec3 v = random.inBox(1.0);
    for (int i = 0; i < n; ++i) {
      Vec3 p;
      if (kind == 0) {
        p = random.inBox(1.0);
      } else if (kind == 1) {  // a 3 x 3 x 3 grid: coplanar facets, points on edges
        p = Vec3(random.integer(0, 2), random.integer(0, 2), random.integer(0, 2)) * 0.5;
      } else if (kind == 2) {  // box corners and their copies
        p = Vec3(random.integer(0, 1), random.integer(0, 1), random.integer(0, 1)) - base;
      } else if (kind == 3) {  // a segment's points, two moved off it by a tiny step
        p = base + random.integer(0, 3) / 3.0 * u;
        if (i < 2) p[random.integer(0, 2)] += (i ? -1e-6 : 1e-6);
      } else {  // a rectangle's corners and copies, one moved off its plane
        p = base + random.integer(0, 1) * u + random.integer(0, 1) * v;
        if (i == 0) p[random.integer(0, 2)] += 1e-6;
      }
      points.push_back(p);
    }
    const ConvexHull small = convexHull(points);
    ASSERT_LE(small.corners.size(), kSmallHullPoints);
    if (small.dimension != 3) continue;
    const std::vector<Vec3> inside = interiorPoints(small.corners, kSmallHullPoints + 1);
    if (inside.empty()) continue;
    ++compared[kind];
    std::vector<Vec3> padded = points;
    padded.insert(padded.end(), inside.begin(), inside.end());
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectSameHull(small, convexHull(padded));
  }
  for (int kind = 0; kind < 5; ++kind) EXPECT_GT(compared[kind], 300) << "kind " << kind;
}

}  // namespace
}  // namespace ssch
