// The exact hull's corners and facets against what is known of simple shapes, and its canonical
// form: the same point set in another order gives the same hull, bit for bit.
#include "ssch/convex_hull.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

}  // namespace
}  // namespace ssch
