// Unit tests of GJK_r on configurations with closed-form distances. The large randomized
// comparison against CGAL's exact distance is gjk_exact_test.cpp.
#include "ssch/gjk.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_random.hpp"

namespace ssch {
namespace {

GjkResult distance(const std::vector<Vec3>& a, double ra, const std::vector<Vec3>& b, double rb) {
  return gjkDistance({a, ra}, {b, rb});
}

std::vector<Vec3> cube(const Vec3& centre, double half) {
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i) {
    points.push_back(centre + half * Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  }
  return points;
}

void expectDistance(const GjkResult& r, double expected, double scale) {
  EXPECT_LE(r.lower, expected);
  EXPECT_GE(r.upper, expected);
  EXPECT_NEAR(r.upper, expected, 1e-12 * scale);
  EXPECT_TRUE(r.converged);
}

TEST(Gjk, PointToPointSubtractsBothRadii) {
  expectDistance(distance({{0, 0, 0}}, 0.25, {{3, 4, 0}}, 0.75), 4.0, 5.0);
}

TEST(Gjk, CubeFaceEdgeAndCorner) {
  const auto a = cube(Vec3::Zero(), 1.0);
  expectDistance(distance(a, 0, cube(Vec3(5, 0.3, -0.2), 1.0), 0), 3.0, 5.0);           // face-face
  expectDistance(distance(a, 0, {{3, 3, 0}}, 0), std::sqrt(8.0), 5.0);                  // edge
  expectDistance(distance(a, 0, {{2, 3, 4}}, 0.5), std::sqrt(1 + 4 + 9.0) - 0.5, 5.0);  // corner
}

TEST(Gjk, ParallelAndCrossingSegments) {
  expectDistance(distance({{0, 0, 0}, {1, 0, 0}}, 0, {{0.5, 2, 0}, {3, 2, 0}}, 0), 2.0, 3.0);
  expectDistance(distance({{-1, 0, 0}, {1, 0, 0}}, 0.1, {{0, -1, 1}, {0, 1, 1}}, 0.2), 0.7, 2.0);
}

TEST(Gjk, OverlappingAndTouchingGiveZero) {
  const auto a = cube(Vec3::Zero(), 1.0);
  const GjkResult deep = distance(a, 0, cube(Vec3(0.1, 0.2, 0.3), 1.0), 0);
  EXPECT_EQ(deep.lower, 0.0);
  EXPECT_LE(deep.upper, 1e-13);
  const GjkResult touching = distance(a, 0, cube(Vec3(2, 0, 0), 1.0), 0);
  EXPECT_EQ(touching.lower, 0.0);
  EXPECT_LE(touching.upper, 1e-13);
  const GjkResult by_radius = distance(a, 0.6, cube(Vec3(3, 0, 0), 1.0), 0.5);
  EXPECT_EQ(by_radius.lower, 0.0);
  EXPECT_EQ(by_radius.upper, 0.0);
}

TEST(Gjk, DegenerateSetsAtEveryScale) {
  for (double scale : {1e-4, 1e-2, 1.0, 1e3}) {
    SCOPED_TRACE(scale);
    const std::vector<Vec3> duplicates(5, Vec3(scale, 0, 0));
    const std::vector<Vec3> collinear = {Vec3(0, 0, 0), Vec3(scale, 0, 0), Vec3(0.5 * scale, 0, 0),
                                         Vec3(2 * scale, 0, 0)};
    const std::vector<Vec3> coplanar = {Vec3(0, 0, 3 * scale), Vec3(scale, 0, 3 * scale),
                                        Vec3(0, scale, 3 * scale), Vec3(scale, scale, 3 * scale),
                                        Vec3(0.5 * scale, 0.5 * scale, 3 * scale)};
    expectDistance(distance(duplicates, 0, collinear, 0), 0.0, scale);
    expectDistance(distance(collinear, 0, coplanar, 0), 3 * scale, scale);
    expectDistance(distance(duplicates, 0, coplanar, 0), 3 * scale, scale);
    const GjkResult r = distance(coplanar, 0, coplanar, 0);
    EXPECT_EQ(r.lower, 0.0);
    EXPECT_LE(r.upper, 1e-13 * scale);
  }
}

TEST(Gjk, EveryIterationGivesAValidMonotoneLowerBound) {
  test::Random random(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec3> a;
    std::vector<Vec3> b;
    for (int i = 0; i < 24; ++i) a.push_back(random.onSphere());  // unit ball at the origin
    const Vec3 centre = (2.0 + random.uniform(0, 2)) * random.onSphere();
    for (int i = 0; i < 24; ++i) b.push_back(centre + random.onSphere());
    const double exact_upper_bound = centre.norm() + 2.0;  // the hulls lie in unit balls
    GjkState state;
    const SschView va{a, 0.0};
    const SschView vb{b, 0.0};
    gjkBegin(state, va, vb);
    double previous = 0.0;
    while (!gjkIterate(state, va, vb)) {
      const GjkResult r = gjkResult(state, va, vb);
      EXPECT_GE(r.lower, previous);
      EXPECT_LE(r.lower, r.upper);
      EXPECT_LE(r.upper, exact_upper_bound);
      EXPECT_GE(r.lower, 0.0);
      previous = r.lower;
    }
    EXPECT_GE(gjkResult(state, va, vb).lower, centre.norm() - 2.0 - 1e-12);
  }
}

TEST(Gjk, IterationCapStopsWithValidBounds) {
  test::Random random(3);
  std::vector<Vec3> a;
  std::vector<Vec3> b;
  for (int i = 0; i < 32; ++i) a.push_back(random.onSphere());
  for (int i = 0; i < 32; ++i) b.push_back(Vec3(3, 0, 0) + random.onSphere());
  GjkSettings settings;
  settings.max_iterations = 1;
  const GjkResult capped = gjkDistance({a, 0}, {b, 0}, settings);
  const GjkResult full = gjkDistance({a, 0}, {b, 0});
  EXPECT_LE(capped.iterations, 1);
  EXPECT_TRUE(capped.converged);
  EXPECT_LE(capped.lower, full.upper);
  EXPECT_GE(capped.upper, full.lower);
}

TEST(Gjk, WarmStartOnMovedGeometryNeedsFewerIterations) {
  test::Random random(11);
  int cold = 0;
  int warm = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Vec3> a;
    std::vector<Vec3> b;
    for (int i = 0; i < 32; ++i) a.push_back(random.inBox(1.0));
    const Vec3 offset = Vec3(3.0, 0.0, 0.0) + random.inBox(0.5);
    for (int i = 0; i < 32; ++i) b.push_back(offset + random.inBox(1.0));
    GjkState state;
    gjkDistance({a, 0.1}, {b, 0.1}, {}, &state);
    for (Vec3& p : b) p += Vec3(0.0, 0.01, 0.005);  // the next cycle's geometry
    const GjkResult moved_warm = gjkDistance({a, 0.1}, {b, 0.1}, {}, &state);
    const GjkResult moved_cold = gjkDistance({a, 0.1}, {b, 0.1});
    EXPECT_NEAR(moved_warm.upper, moved_cold.upper, 1e-12);
    warm += moved_warm.iterations;
    cold += moved_cold.iterations;
  }
  EXPECT_LT(warm, cold);
}

TEST(Gjk, FlopsAreDeterministicAndWithinTheDocumentedWorstCase) {
  test::Random random(5);
  std::vector<Vec3> a;
  std::vector<Vec3> b;
  for (int i = 0; i < 16; ++i) a.push_back(random.inBox(1.0));
  for (int i = 0; i < 8; ++i) b.push_back(Vec3(2.5, 0.5, 0) + random.inBox(1.0));
  const GjkResult first = gjkDistance({a, 0}, {b, 0});
  const GjkResult second = gjkDistance({a, 0}, {b, 0});
  EXPECT_EQ(first.flops, second.flops);
  EXPECT_LE(first.flops,
            gjkWorstCaseBeginFlops(16, 8) + gjkWorstCaseIterationFlops(16, 8) * first.iterations);
  EXPECT_EQ(gjkWorstCaseIterationFlops(16, 8), 12u * (16 + 8) + 9753);
  EXPECT_GT(first.flops, 6u * (16 + 8) * first.iterations);
}

TEST(Gjk, WitnessPointsLieOnTheSurfaces) {
  const GjkResult r = distance({{0, 0, 0}}, 1.0, {{10, 0, 0}}, 2.0);
  EXPECT_TRUE(r.closest_a.isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(r.closest_b.isApprox(Vec3(8, 0, 0)));
}

}  // namespace
}  // namespace ssch
