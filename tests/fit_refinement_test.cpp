// Tests of the refinement of the best local minimum (refinement.hpp): on a box, an SLP run that
// provably stops in a worse local minimum (the circumscribed capsule, in closed form) is refined
// to a far smaller body, and from another stuck minimum to the box itself; on a seeded set of
// random bodies the refinement never increases the volume, and the fit with it is seeded and
// thread-independent.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "box_corners.hpp"
#include "ssch/convex_hull.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/refinement.hpp"
#include "ssch/fit/slp_optimizer.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using test::boxCorners;
using test::Random;

BatchOptimizer slpBatch(const FitObjective& objective) {
  return [&objective](const std::vector<std::vector<Vec3>>& starts) {
    std::vector<LocalResult> results;
    for (const std::vector<Vec3>& start : starts) results.push_back(optimizeSlp(objective, start));
    return results;
  };
}

// A box with half-extents a > b > c at n = 8: the optimum is the box itself (its 8 corners as P,
// r = 0, volume 8abc; no convex body containing the box is smaller). Two SLP runs that provably
// stop in worse local minima:
//  - from the long mid-axis with each end point repeated 4 times (as the fewer-points start does
//    with a capsule): copies get equal gradients, so the SLP stays at the circumscribed capsule,
//    segment 2a, radius sqrt(b^2 + c^2), volume pi r^2 2a + 4/3 pi r^3 (closed form);
//  - from 8 points 1e-3 apart on the long axis: the SLP stops at 2.68 x the box.
// The refinement leaves the capsule for a far smaller body (the default rounds), and from the
// second minimum reaches the box itself (16 rounds; seeded, so deterministic).
TEST(FitRefinement, LeavesStuckMinimaOfABoxAndReachesTheBox) {
  const Vec3 half(1.0, 0.6, 0.3);
  const double box = 8.0 * half.prod();
  const FitObjective objective(boxCorners(half));
  std::vector<Vec3> capsule;
  std::vector<Vec3> clustered;
  for (int k = 0; k < 8; ++k) {
    capsule.emplace_back(k & 1 ? half.x() : -half.x(), 0.0, 0.0);
    clustered.emplace_back(1e-3 * k, 0.0, 0.0);
  }
  const double r = std::hypot(half.y(), half.z());
  const double capsule_volume =
      std::numbers::pi * r * r * 2.0 * half.x() + 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const LocalResult stuck = optimizeSlp(objective, capsule);
  ASSERT_NEAR(stuck.volume, capsule_volume, 1e-9 * capsule_volume) << "the premise";

  RefineOptions options;
  options.rounds = FitOptions{}.refine_rounds;
  const Refined refined = refine(objective, stuck, options, slpBatch(objective));
  EXPECT_LE(refined.best.volume, 0.6 * capsule_volume);
  EXPECT_GE(refined.best.volume, box * (1 - 1e-9));  // the lower bound
  EXPECT_GT(refined.accepted, 0);

  const LocalResult stuck2 = optimizeSlp(objective, clustered);
  ASSERT_GT(stuck2.volume, 2.5 * box) << "the premise";
  options.rounds = 16;
  const Refined boxed = refine(objective, stuck2, options, slpBatch(objective));
  EXPECT_NEAR(boxed.best.volume, box, 1e-6 * box);
  EXPECT_LE(boxed.best.radius, 1e-6);
}

// Relocation against a hand-made case: points on a segment [-1, 1] x {0} x {0}, the third at the
// origin, and a target at (0, 0.5, 0) off the segment. Without an end point the others' hull is
// [0, 1] or [-1, 0], 1 from the other end (a capsule of length 1 and radius 1); without the origin
// it is the whole segment, 0.5 from that target (length 2, radius 0.5, far smaller): so the origin
// is the least useful point, and it moves onto (0, 0.5, 0), the target that decides the radius.
// Then conv P is the triangle, which contains every target.
TEST(FitRefinement, RelocationMovesTheRedundantPointToTheFarthestTarget) {
  const std::vector<Vec3> targets{{-1, 0, 0}, {1, 0, 0}, {0, 0.5, 0}, {0.2, 0.1, 0}};
  const FitObjective objective(targets);
  const std::vector<Vec3> points{{-1, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  const std::vector<Vec3> moved = relocateLeastUsefulPoint(objective, points);
  ASSERT_EQ(moved.size(), 3u);
  EXPECT_EQ(moved[0], points[0]);
  EXPECT_EQ(moved[1], Vec3(0, 0.5, 0));
  EXPECT_EQ(moved[2], points[2]);
  EXPECT_LE(objective.radius(moved), 1e-12);
  EXPECT_LE(objective.radius(moved), objective.radius(points));
}

// On seeded random bodies (point clouds and rotated boxes) at n = 3 and 5: refinement never returns
// a larger volume than it was given, and fitBody with it is never larger than without it (both
// validated exactly; the same search before the refinement, so only rounding of the validation's
// raise of r separates equal results).
TEST(FitRefinement, NeverIncreasesTheVolume) {
  Random random(20261215);
  int improved = 0;
  for (int body = 0; body < 4; ++body) {
    std::vector<Vec3> cloud;
    if (body % 2 == 0) {
      for (int i = 0; i < 40; ++i) cloud.push_back(random.inBox(1.0));
    } else {
      const Eigen::Matrix3d rotation = random.rotation();
      const Vec3 half(random.uniform(0.5, 1.0), random.uniform(0.2, 0.5), random.uniform(0.1, 0.2));
      for (const Vec3& c : boxCorners(half)) cloud.push_back(rotation * c);
      for (int i = 0; i < 20; ++i) cloud.push_back(rotation * half.cwiseProduct(random.inBox(1.0)));
    }
    const BodyPoints prepared = prepareBody(cloud, "random");
    const FitObjective objective(prepared.hull);
    for (int n = 3; n <= 5; n += 2) {
      std::vector<Vec3> start(prepared.hull.begin(), prepared.hull.begin() + n);
      const LocalResult local = optimizeSlp(objective, start);
      RefineOptions options;
      options.rounds = 3;
      options.seed = static_cast<std::uint64_t>(body + 1);
      const Refined refined = refine(objective, local, options, slpBatch(objective));
      EXPECT_LE(refined.best.volume, local.volume) << "body " << body << " n " << n;
      const bool smaller = refined.best.volume < local.volume;
      EXPECT_EQ(smaller, refined.accepted > 0) << "body " << body << " n " << n;

      FitOptions fit;
      fit.points = n;
      fit.restarts = 20;
      fit.threads = 1;
      fit.refine_rounds = 0;
      const double plain = fitBody(prepared, "random", fit).stats.volume;
      fit.refine_rounds = 3;
      const FittedBody with = fitBody(prepared, "random", fit);
      EXPECT_LE(with.stats.volume, plain) << "body " << body << " n " << n;
      if (with.stats.volume < plain * (1 - 1e-3)) ++improved;
    }
  }
  RecordProperty("improved_by_more_than_0.1_percent", improved);
}

// The refinement's draws are seeded and its candidates are taken in order: the fit is bit-identical
// for any thread count.
TEST(FitRefinement, BitIdenticalForAnyThreadCount) {
  Random random(7);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 60; ++i) cloud.push_back(random.inBox(1.0));
  const BodyPoints prepared = prepareBody(cloud, "cloud");
  FitOptions fit;
  fit.points = 5;
  fit.restarts = 100;
  fit.refine_rounds = 4;
  fit.threads = 1;
  const FittedBody one = fitBody(prepared, "cloud", fit);
  fit.threads = 3;
  const FittedBody three = fitBody(prepared, "cloud", fit);
  EXPECT_EQ(one.shape.radius(), three.shape.radius());
  ASSERT_EQ(one.shape.points().size(), three.shape.points().size());
  for (std::size_t i = 0; i < one.shape.points().size(); ++i) {
    EXPECT_EQ(one.shape.points()[i], three.shape.points()[i]);
  }
  EXPECT_EQ(one.stats.refined, three.stats.refined);
}

}  // namespace
}  // namespace ssch::fit
