#include "ssch/point_distance.hpp"

#include <gtest/gtest.h>

#include "oracle/brute_force_distance.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

TEST(PointDistance, MatchesBruteForceOnRandomSschs) {
  test::Random random(21);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Vec3> points;
    const int n = random.integer(1, 8);
    for (int i = 0; i < n; ++i) points.push_back(random.inBox(1.0));
    const double radius = random.uniform(0.0, 0.3);
    const Vec3 x = random.inBox(2.5);
    const PointDistance pd = pointDistance({points, radius}, x);
    const double exact = oracle::bruteForcePointHullDistance(points, x);
    EXPECT_NEAR(pd.hull_distance, exact, 1e-12);
    EXPECT_NEAR(pd.distance, exact - radius, 1e-12);
    double sum = 0.0;
    for (int k = 0; k < pd.count; ++k) {
      EXPECT_GE(pd.weight[k], 0.0);
      sum += pd.weight[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(PointDistance, InsideTheHullIsMinusTheRadiusWithZeroPointGradient) {
  const std::vector<Vec3> tetra = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const PointDistance pd = pointDistance({tetra, 0.2}, Vec3(0.1, 0.1, 0.1));
  EXPECT_EQ(pd.hull_distance, 0.0);
  EXPECT_DOUBLE_EQ(pd.distance, -0.2);
  std::vector<Vec3> grad(4);
  EXPECT_EQ(pointDistanceGradient(pd, grad), -1.0);
  for (const Vec3& g : grad) EXPECT_EQ(g.norm(), 0.0);
}

TEST(PointDistance, GradientMatchesCentralDifferences) {
  test::Random random(22);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec3> points;
    const int n = random.integer(1, 6);
    for (int i = 0; i < n; ++i) points.push_back(random.inBox(1.0));
    const Vec3 x = 2.0 * random.onSphere() * random.uniform(1.2, 2.0);
    const PointDistance pd = pointDistance({points, 0.1}, x);
    if (pd.hull_distance < 1e-3) continue;
    std::vector<Vec3> grad(points.size());
    pointDistanceGradient(pd, grad);
    const double h = 1e-6;
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (int axis = 0; axis < 3; ++axis) {
        std::vector<Vec3> plus = points;
        std::vector<Vec3> minus = points;
        plus[i][axis] += h;
        minus[i][axis] -= h;
        const double numeric = (oracle::bruteForcePointHullDistance(plus, x) -
                                oracle::bruteForcePointHullDistance(minus, x)) /
                               (2 * h);
        EXPECT_NEAR(grad[i][axis], numeric, 1e-5) << "point " << i << " axis " << axis;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace ssch
