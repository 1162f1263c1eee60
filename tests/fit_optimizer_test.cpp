// Tests of the fitter's optimisation (paper Sec. V-B) on shapes whose optimal SSCH is known:
// n = 1 against CGAL's minimum enclosing sphere, a tessellated capsule at n = 2, a box at n = 8.
// Also: eq. 34, Brent's line search, seeded determinism across thread counts.
#include <CGAL/Min_sphere_of_spheres_d.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_3.h>
#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include "oracle/brute_force_distance.hpp"
#include "ssch/convex_hull.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/initial_guess.hpp"
#include "ssch/fit/line_search.hpp"
#include "ssch/fit/radius.hpp"
#include "ssch/fit/validation.hpp"
#include "ssch/volume.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using test::Random;

FittedBody fit(const std::vector<Vec3>& vertices, int n, int restarts, int threads = 2) {
  FitOptions options;
  options.points = n;
  options.restarts = restarts;
  options.threads = threads;
  return fitBody(prepareBody(vertices, "test"), "test", options);
}

double minSphereRadius(const std::vector<Vec3>& points) {
  using K = CGAL::Simple_cartesian<double>;
  using Traits = CGAL::Min_sphere_of_spheres_d_traits_3<K, double>;
  using MinSphere = CGAL::Min_sphere_of_spheres_d<Traits>;
  std::vector<Traits::Sphere> spheres;
  for (const Vec3& p : points) spheres.emplace_back(K::Point_3(p.x(), p.y(), p.z()), 0.0);
  MinSphere ms(spheres.begin(), spheres.end());  // radius() is not const
  return ms.radius();
}

// A tessellated capsule: segment a-b, radius R; every vertex on the capsule's surface (rings
// around the axis on the cylinder and on both half spheres, and the two poles).
std::vector<Vec3> capsuleMesh(const Vec3& a, const Vec3& b, double radius, int around,
                              int cap_rings, int body_rings) {
  const Vec3 axis = (b - a).normalized();
  const Vec3 u = axis.unitOrthogonal();
  const Vec3 v = axis.cross(u);
  std::vector<Vec3> out;
  auto ring = [&](const Vec3& centre, double along, double across) {
    for (int k = 0; k < around; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / around;
      out.push_back(centre +
                    radius * (along * axis + across * (std::cos(phi) * u + std::sin(phi) * v)));
    }
  };
  for (int i = 1; i <= cap_rings; ++i) {
    const double theta = 0.5 * std::numbers::pi * i / (cap_rings + 1);  // from the pole
    ring(b, std::cos(theta), std::sin(theta));
    ring(a, -std::cos(theta), std::sin(theta));
  }
  for (int i = 0; i <= body_rings; ++i) ring(a + (b - a) * i / body_rings, 0.0, 1.0);
  out.push_back(b + radius * axis);
  out.push_back(a - radius * axis);
  return out;
}

// Box surface grid: `cells` x `cells` quads on every face.
std::vector<Vec3> boxMesh(const Vec3& half, int cells) {
  std::vector<Vec3> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      for (int i = 0; i <= cells; ++i) {
        for (int j = 0; j <= cells; ++j) {
          Vec3 p;
          p[axis] = side * half[axis];
          p[(axis + 1) % 3] = half[(axis + 1) % 3] * (2.0 * i / cells - 1.0);
          p[(axis + 2) % 3] = half[(axis + 2) % 3] * (2.0 * j / cells - 1.0);
          out.push_back(p);
        }
      }
    }
  }
  return out;
}

TEST(FitRadius, Eq34IsTheLargestHullDistance) {
  Random random(7);
  std::vector<Vec3> points, targets;
  for (int i = 0; i < 5; ++i) points.push_back(random.inBox(1.0));
  for (int i = 0; i < 200; ++i) targets.push_back(random.inBox(2.0));
  double expected = 0.0;
  for (const Vec3& x : targets) {
    expected = std::max(expected, oracle::bruteForcePointHullDistance(points, x));
  }
  EXPECT_NEAR(enclosingRadius(points, targets), expected, 1e-12);
  FarTargets far;
  const BoundedRadius complete = enclosingRadiusBounded(points, targets, 1e9, far);
  EXPECT_TRUE(complete.complete);
  EXPECT_EQ(complete.radius, enclosingRadius(points, targets));  // bit for bit
  EXPECT_TRUE(far.indices().empty());
  const BoundedRadius early = enclosingRadiusBounded(points, targets, 0.1, far);
  EXPECT_FALSE(early.complete);
  EXPECT_GT(early.radius, 0.1);  // stops early, above
  ASSERT_EQ(far.indices().size(), 1u);
  EXPECT_EQ(early.radius, hullDistance(points, targets[far.indices()[0]]));
  // With probes that do not stop it, the scan still measures every target.
  const BoundedRadius again = enclosingRadiusBounded(points, targets, complete.radius, far);
  EXPECT_TRUE(again.complete);
  EXPECT_EQ(again.radius, complete.radius);
  // Near a reference: the same value by the Hausdorff bound.
  const RadiusNear near(points, targets);
  std::vector<Vec3> moved = points;
  for (Vec3& p : moved) p += 0.01 * random.inBox(1.0);
  EXPECT_NEAR(near(moved), enclosingRadius(moved, targets), 1e-12);
}

// RadiusNear skips targets by two upper bounds; the target of the largest distance must never be
// skipped, so the value is bit for bit the largest distance. On a smooth body most targets lie
// near the maximum, where the per-target bound does the skipping; far from the origin, rounding
// of the coordinates matters more than that of the distances.
TEST(FitRadius, FarTargetsKeepTheMostRecentFirstWithoutRepeats) {
  FarTargets far;
  for (std::uint32_t j = 0; j < 20; ++j) far.remember(j);  // 0..3 drop out
  std::vector<std::uint32_t> expected;
  for (std::uint32_t j = 19; j >= 4; --j) expected.push_back(j);
  EXPECT_EQ(std::vector<std::uint32_t>(far.indices().begin(), far.indices().end()), expected);
  far.remember(10);  // already there: moves to the front, nothing drops out
  expected.erase(std::find(expected.begin(), expected.end(), 10u));
  expected.insert(expected.begin(), 10u);
  EXPECT_EQ(std::vector<std::uint32_t>(far.indices().begin(), far.indices().end()), expected);
  far.remember(3);  // new and full: the oldest (4) drops out
  expected.pop_back();
  expected.insert(expected.begin(), 3u);
  EXPECT_EQ(std::vector<std::uint32_t>(far.indices().begin(), far.indices().end()), expected);
}

TEST(FitRadius, NearAReferenceItIsTheLargestDistanceBitForBit) {
  Random random(11);
  for (const double offset : {0.0, 1000.0}) {
    std::vector<Vec3> targets;
    for (int j = 0; j < 3000; ++j) {
      targets.push_back(random.onSphere().cwiseProduct(Vec3(0.1, 0.05, 0.2)) +
                        Vec3::Constant(offset));
    }
    for (int n : {1, 2, 4, 8}) {
      std::vector<Vec3> reference;
      for (int i = 0; i < n; ++i) {
        reference.push_back(0.8 * random.onSphere().cwiseProduct(Vec3(0.1, 0.05, 0.2)) +
                            Vec3::Constant(offset));
      }
      const RadiusNear near(reference, targets);
      // 3,000 targets, of which RadiusNear sorts the largest 1,024: the large steps make it scan
      // the others too.
      for (const double step : {0.0, 1e-9, 1e-5, 1e-3, 0.05, 0.2}) {
        std::vector<Vec3> moved = reference;
        for (Vec3& p : moved) p += step * random.inBox(1.0);
        EXPECT_EQ(near(moved), enclosingRadius(moved, targets))
            << "offset " << offset << ", n " << n << ", step " << step;
      }
    }
  }
}

// TargetDistances measures only the targets that can reach the threshold. Against brute force:
// every bound holds, every target at or above the threshold is measured (exactly pointDistance),
// and the radius is enclosingRadius's bit for bit, as P moves by steps of every size.
TEST(FitRadius, TargetDistancesBoundWhatTheyDoNotMeasure) {
  Random random(13);
  std::vector<Vec3> targets;
  for (int j = 0; j < 2000; ++j) {
    targets.push_back(random.onSphere().cwiseProduct(Vec3(0.1, 0.05, 0.2)));
  }
  for (int n : {1, 3, 4, 8}) {
    std::vector<Vec3> points;
    for (int i = 0; i < n; ++i) {
      points.push_back(0.8 * random.onSphere().cwiseProduct(Vec3(0.1, 0.05, 0.2)));
    }
    TargetDistances distances(targets);
    std::size_t skipped = 0;
    for (int move = 0; move < 40; ++move) {
      // Mostly small steps, as the SLP's late iterations take; some large; some none.
      const double step = move % 10 == 9 ? 0.05 : move % 5 == 4 ? 0.0 : 1e-4 * (move % 4);
      for (Vec3& p : points) p += step * random.inBox(1.0);
      const double exact = enclosingRadius(points, targets);
      // Thresholds below r(P) as the SLP passes them, and one above (a too optimistic r).
      const double threshold = move % 7 == 6 ? 1.01 * exact : exact - 0.01 * (move % 3);
      const double radius = distances.update(points, threshold);
      EXPECT_EQ(radius, exact) << "n " << n << ", move " << move;
      for (std::size_t j = 0; j < targets.size(); ++j) {
        const double truth = oracle::bruteForcePointHullDistance(points, targets[j]);
        const PointDistance& pd = distances.distances()[j];
        if (distances.measured(j)) {
          ASSERT_EQ(pd.hull_distance, pointDistance({points, 0.0}, targets[j]).hull_distance);
        } else {
          ++skipped;
          ASSERT_GE(pd.hull_distance, truth - 1e-15) << "j " << j;
          ASSERT_LT(truth, threshold) << "j " << j;
        }
      }
      // RadiusNear takes the bounds in place of distances, as the SLP's line search does.
      const RadiusNear near(points, targets, distances.distances());
      std::vector<Vec3> moved = points;
      for (Vec3& p : moved) p += 1e-3 * random.inBox(1.0);
      EXPECT_EQ(near(moved), enclosingRadius(moved, targets)) << "n " << n << ", move " << move;
    }
    EXPECT_GT(skipped, targets.size() * 10) << "n " << n;  // it does skip
  }
}

TEST(FitLineSearch, BrentFindsTheMinimumOfSmoothAndKinkedFunctions) {
  const BrentResult smooth =
      brentMinimize([](double t) { return (t - 0.7) * (t - 0.7) + 1.0; }, 0.0, 2.0, 1.0);
  EXPECT_NEAR(smooth.x, 0.7, 1e-6);
  EXPECT_LT(smooth.evaluations, 15);
  const BrentResult kink =
      brentMinimize([](double t) { return std::abs(t - 1.3) + 0.1 * t; }, 0.0, 2.0, 1.0);
  EXPECT_NEAR(kink.x, 1.3, 1e-5);
}

TEST(FitInitialGuess, PicksAreSeededDistinctAndUniform) {
  const std::vector<std::uint32_t> a = randomPicks(10, 4, 2000, 5);
  EXPECT_EQ(a, randomPicks(10, 4, 2000, 5));
  EXPECT_NE(a, randomPicks(10, 4, 2000, 6));
  std::vector<int> count(10, 0);
  for (std::size_t k = 0; k < a.size(); k += 4) {
    for (int i = 0; i < 3; ++i) EXPECT_LT(a[k + i], a[k + i + 1]);  // sorted, so distinct
    for (int i = 0; i < 4; ++i) ++count[a[k + i]];
  }
  for (int c : count) EXPECT_NEAR(c, 800, 120);  // 2000 x 4 / 10 each
}

TEST(FitInitialGuess, KeepsTheBestDistinctPicksInOrder) {
  Random random(3);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 60; ++i) cloud.push_back(random.inBox(1.0));
  const FitObjective objective(convexHull(cloud).corners);
  InitialGuessOptions options;
  options.points = 3;
  options.restarts = 300;
  options.keep = 5;
  const std::vector<InitialGuess> guesses = randomInitialGuesses(objective, options);
  ASSERT_EQ(guesses.size(), 5u);
  // Against a brute-force evaluation of every restart.
  const std::vector<std::uint32_t> picks =
      randomPicks(objective.targets().size(), 3, options.restarts, options.seed);
  std::vector<std::pair<double, int>> all;
  for (int k = 0; k < options.restarts; ++k) {
    std::vector<Vec3> p;
    for (int i = 0; i < 3; ++i) p.push_back(objective.targets()[picks[3 * k + i]]);
    all.push_back({objective.objective(p), k});
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(guesses[0].restart, all[0].second);
  EXPECT_DOUBLE_EQ(guesses[0].volume, all[0].first);
  for (std::size_t i = 1; i < guesses.size(); ++i)
    EXPECT_GE(guesses[i].volume, guesses[i - 1].volume);
}

// Contracted picks: restart k's hull vertices q moved to c + 0.6 (q - c), c the targets'
// centroid, ranked by their own eq. 34 volume, against a brute-force evaluation of every restart.
TEST(FitInitialGuess, ContractedPicksMoveTowardTheCentroid) {
  Random random(4);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 60; ++i) cloud.push_back(random.inBox(1.0) + Vec3(2, -1, 0.5));
  const FitObjective objective(convexHull(cloud).corners);
  const std::span<const Vec3> targets = objective.targets();
  InitialGuessOptions options;
  options.points = 4;
  options.restarts = 300;
  options.keep = 3;
  options.contraction = kContraction;
  const std::vector<InitialGuess> guesses = randomInitialGuesses(objective, options);
  ASSERT_EQ(guesses.size(), 3u);
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : targets) centroid += q;
  centroid /= static_cast<double>(targets.size());
  const std::vector<std::uint32_t> picks =
      randomPicks(targets.size(), 4, options.restarts, options.seed);
  auto contracted = [&](int k) {
    std::vector<Vec3> p;
    for (int i = 0; i < 4; ++i)
      p.push_back(centroid + kContraction * (targets[picks[4 * k + i]] - centroid));
    return p;
  };
  std::vector<std::pair<double, int>> all;
  for (int k = 0; k < options.restarts; ++k) all.push_back({objective.objective(contracted(k)), k});
  std::sort(all.begin(), all.end());
  for (std::size_t i = 0; i < guesses.size(); ++i) {
    EXPECT_EQ(guesses[i].restart, all[i].second);
    EXPECT_NEAR(guesses[i].volume, all[i].first, 1e-12 * all[i].first);
    EXPECT_EQ(guesses[i].contraction, kContraction);
    const std::vector<Vec3> expected = contracted(guesses[i].restart);
    for (int j = 0; j < 4; ++j) EXPECT_LT((guesses[i].points[j] - expected[j]).norm(), 1e-14);
  }
  // The contracted points lie strictly inside the hull, so eq. 34 needs a radius > 0.
  EXPECT_GT(guesses[0].radius, 0.0);
}

// The bounding-box starts against closed forms: on a box, the 8 corners of the box (r = 0,
// volume = the box's) in every frame that finds it, and at n = 4 the mid-rectangle of the two long
// axes with r = the short half-extent: a slab of thickness 2c, half-cylinders around the
// rectangle and a ball, 8ab c + pi c^2 (2a + 2b) + 4/3 pi c^3.
TEST(FitInitialGuess, BoxStartsAreTheBoundingBoxAndItsMidRectangle) {
  const Vec3 half(0.15, 0.1, 0.05);
  const double box = 8.0 * half.prod();
  Random random(9);
  const Eigen::Matrix3d rotation = random.rotation();
  std::vector<Vec3> rotated;
  for (const Vec3& p : boxMesh(half, 6)) rotated.push_back(rotation * p + Vec3(0.3, -0.2, 0.1));
  for (const bool turned : {false, true}) {
    const FitObjective objective(convexHull(turned ? rotated : boxMesh(half, 6)).corners);
    const std::vector<InitialGuess> corners =
        boxStarts(objective, 8, boxFrames(objective.targets()));
    ASSERT_FALSE(corners.empty());
    EXPECT_EQ(corners.front().restart, kBoxStart);  // CGAL's OBB comes first
    for (const InitialGuess& g : corners) {
      ASSERT_EQ(g.points.size(), 8u);
      EXPECT_LE(g.radius, 1e-12);  // the box contains every target
      EXPECT_GE(g.volume, box * (1 - 1e-9));
      // r = eq. 34, against brute force.
      double r = 0.0;
      for (const Vec3& x : objective.targets()) {
        r = std::max(r, oracle::bruteForcePointHullDistance(g.points, x));
      }
      EXPECT_NEAR(g.radius, r, 1e-12);
    }
    // The optimal OBB of a box is the box (CGAL's search is heuristic: 1e-6).
    EXPECT_NEAR(corners.front().volume, box, 1e-6 * box) << (turned ? "rotated" : "aligned");
    const std::vector<InitialGuess> slabs = boxStarts(objective, 4, boxFrames(objective.targets()));
    const double a = half.x(), b = half.y(), c = half.z();
    const double slab = 8 * a * b * c + std::numbers::pi * c * c * (2 * a + 2 * b) +
                        4.0 / 3.0 * std::numbers::pi * c * c * c;
    ASSERT_FALSE(slabs.empty());
    EXPECT_EQ(slabs.front().points.size(), 4u);
    EXPECT_NEAR(slabs.front().radius, c, 1e-6 * c);
    EXPECT_NEAR(slabs.front().volume, slab, 1e-5 * slab);
  }
  // The axis-aligned box: the start in the body's own axes (or an equal earlier one, which
  // replaces it) is the box itself, to rounding.
  const FitObjective aligned(convexHull(boxMesh(half, 6)).corners);
  const std::vector<InitialGuess> own = boxStarts(aligned, 8, boxFrames(aligned.targets()));
  EXPECT_TRUE(std::any_of(own.begin(), own.end(), [&](const InitialGuess& g) {
    return g.radius == 0.0 && std::abs(g.volume - box) <= 1e-12 * box;
  }));
}

// Two offset boxes, the collision boxes of baxter's gripper fingers (l_gripper_l_finger in its
// URDF): a base [-0.01, 0] x [-0.028, 0.022] x [-0.0002, 0.0168] and a blade [-0.005, 0.005] x
// [0.0105, 0.024] x [0.00515, 0.11785] on it, by their corners, turned by `rotation`; the base
// first, then the blade, each corner k with bit 0, 1, 2 choosing the high x, y, z.
struct Slab {
  Vec3 lo, hi;
};
const Slab kFingerBase{Vec3(-0.01, -0.028, -0.0002), Vec3(0.0, 0.022, 0.0168)};
const Slab kFingerBlade{Vec3(-0.005, 0.0105, 0.00515), Vec3(0.005, 0.024, 0.11785)};

Vec3 corner(const Slab& box, int k) {
  return {k & 1 ? box.hi.x() : box.lo.x(), k & 2 ? box.hi.y() : box.lo.y(),
          k & 4 ? box.hi.z() : box.lo.z()};
}

std::vector<Vec3> finger(const Eigen::Matrix3d& rotation) {
  std::vector<Vec3> corners;
  for (const Slab& box : {kFingerBase, kFingerBlade}) {
    for (int k = 0; k < 8; ++k) corners.push_back(rotation * corner(box, k));
  }
  return corners;
}

// The frustum starts against closed forms: along z, the top face's rectangle (the blade's top)
// over the bottom face's (the base's bottom), r by eq. 34 (brute force); on a box every frustum
// is the box start, so there is none.
TEST(FitInitialGuess, FrustumStartsSpanTheEndFaces) {
  const FitObjective objective(convexHull(finger(Eigen::Matrix3d::Identity())).corners);
  ASSERT_EQ(objective.targets().size(), 14u);  // two of the blade's foot are inside the hull
  std::vector<Vec3> ends;
  for (int k = 0; k < 4; ++k) ends.push_back(corner(kFingerBase, k));
  for (int k = 4; k < 8; ++k) ends.push_back(corner(kFingerBlade, k));
  bool found = false;
  for (const InitialGuess& g : boxStarts(objective, 8, boxFrames(objective.targets()))) {
    if (g.restart > kFrustumStart) continue;
    ASSERT_EQ(g.points.size(), 8u);
    bool same = true;
    for (const Vec3& e : ends) {
      same = same && std::any_of(g.points.begin(), g.points.end(),
                                 [&](const Vec3& p) { return (p - e).norm() < 1e-12; });
    }
    if (!same) continue;
    found = true;
    double r = 0.0;
    for (const Vec3& x : objective.targets()) {
      r = std::max(r, oracle::bruteForcePointHullDistance(g.points, x));
    }
    EXPECT_NEAR(g.radius, r, 1e-15);
    EXPECT_GT(g.radius, 0.0);  // the base's top edges stick out of the narrow frustum
  }
  EXPECT_TRUE(found) << "no frustum start spans the blade's top and the base's bottom";
  // At n = 4 the faces' mid-segments along their longer sides (y for both).
  const std::vector<Vec3> segments{{0, 0.0105, 0.11785},
                                   {0, 0.024, 0.11785},
                                   {-0.005, -0.028, -0.0002},
                                   {-0.005, 0.022, -0.0002}};
  const std::vector<InitialGuess> starts4 = boxStarts(objective, 4, boxFrames(objective.targets()));
  EXPECT_TRUE(std::any_of(starts4.begin(), starts4.end(), [&](const InitialGuess& g) {
    return g.restart <= kFrustumStart &&
           std::all_of(segments.begin(), segments.end(), [&](const Vec3& e) {
             return std::any_of(g.points.begin(), g.points.end(),
                                [&](const Vec3& p) { return (p - e).norm() < 1e-12; });
           });
  })) << "no segment frustum at n = 4";

  const FitObjective box(convexHull(boxMesh(Vec3(0.15, 0.1, 0.05), 6)).corners);
  for (const InitialGuess& g : boxStarts(box, 8, boxFrames(box.targets()))) {
    EXPECT_GT(g.restart, kFrustumStart);
  }
}

// (a) n = 1 is the minimum enclosing sphere.
TEST(FitOptimizer, OnePointIsTheMinimumEnclosingSphere) {
  Random random(11);
  double worst = 0.0;
  double seconds = 0.0;
  for (int cloud = 0; cloud < 20; ++cloud) {
    const Eigen::Matrix3d rotation = random.rotation();
    const Vec3 axes(random.uniform(0.05, 0.5), random.uniform(0.05, 0.5),
                    random.uniform(0.05, 0.5));
    const Vec3 centre = random.inBox(1.0);
    std::vector<Vec3> points;
    const int count = random.integer(20, 400);
    for (int i = 0; i < count; ++i) {
      // Half of the clouds fill a box, half lie on an ellipsoid.
      const Vec3 local = cloud % 2 ? random.inBox(1.0) : Vec3(random.onSphere());
      points.push_back(centre + rotation * axes.cwiseProduct(local));
    }
    const FittedBody body = fit(points, 1, 50);
    const double expected = minSphereRadius(points);
    EXPECT_NEAR(body.shape.radius(), expected, 1e-6 * expected) << "cloud " << cloud;
    EXPECT_EQ(body.stats.points, 1);
    worst = std::max(worst, std::abs(body.shape.radius() - expected) / expected);
    seconds += body.stats.seconds;
  }
  std::printf("n = 1 on 20 clouds: largest relative radius difference to CGAL %.2e, %.2f s\n",
              worst, seconds);
}

// (b) A capsule mesh is recovered at n = 2.
TEST(FitOptimizer, RecoversATessellatedCapsule) {
  Random random(5);
  const Vec3 a = random.inBox(0.5);
  const Vec3 b = a + 0.4 * random.onSphere();
  const double radius = 0.06;
  const std::vector<Vec3> mesh = capsuleMesh(a, b, radius, 48, 12, 10);
  const FittedBody body = fit(mesh, 2, 200);
  ASSERT_EQ(body.shape.size(), 2u);
  const double length = (b - a).norm();
  Vec3 p0 = body.shape.points()[0];
  Vec3 p1 = body.shape.points()[1];
  if ((p0 - a).norm() > (p1 - a).norm()) std::swap(p0, p1);
  EXPECT_LT((p0 - a).norm(), 1e-3 * length);
  EXPECT_LT((p1 - b).norm(), 1e-3 * length);
  EXPECT_NEAR(body.shape.radius(), radius, 1e-3 * radius);
  const double capsule = std::numbers::pi * radius * radius * length +
                         4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  // The vertices fit the true capsule; 3e-8: the search sees them snapped to 2^-30 of the size
  // (canonical_frame.hpp), the validation raises r to contain the originals (measured 1.1e-8).
  EXPECT_LE(body.stats.volume, capsule * (1 + 3e-8));
  EXPECT_GT(body.stats.volume, 0.99 * capsule);
  std::printf(
      "capsule: end points off by %.2e and %.2e of the length, r off by %.2e relative, "
      "volume / true capsule %.9f, %d SLP iterations, %.2f s\n",
      (p0 - a).norm() / length, (p1 - b).norm() / length,
      std::abs(body.shape.radius() / radius - 1), body.stats.volume / capsule,
      body.stats.slp_iterations, body.stats.seconds);
}

// (c) A box is recovered at n = 8, rotated (so its face grids are no longer exactly flat and
// the hull keeps many nearly coplanar vertices) and axis-aligned (8 hull vertices: exact).
TEST(FitOptimizer, RecoversABoxAtEightPoints) {
  Random random(9);
  const Vec3 half(0.15, 0.1, 0.05);
  const double box = 8.0 * half.prod();
  const Eigen::Matrix3d rotation = random.rotation();
  std::vector<Vec3> rotated;
  for (const Vec3& p : boxMesh(half, 6)) rotated.push_back(rotation * p + Vec3(0.3, -0.2, 0.1));
  const FittedBody body = fit(rotated, 8, 300);
  EXPECT_NEAR(body.stats.volume, box, 0.01 * box);
  std::printf("rotated box: %zu hull vertices, volume/box %.6f, volume/hull %.6f, %.2f s\n",
              body.stats.hull_vertices, body.stats.volume / box, *body.stats.volume_ratio,
              body.stats.seconds);

  const FittedBody aligned = fit(boxMesh(half, 6), 8, 300);
  EXPECT_EQ(aligned.stats.hull_vertices, 8u);
  EXPECT_EQ(aligned.shape.radius(), 0.0);
  EXPECT_NEAR(aligned.stats.volume, box, 1e-12);
}

// (d) The finger at n = 8 is at most a frustum that contains it, in closed form: the blade's top
// rectangle at z1 = 0.11785 over a rectangle at z0 = -0.0002 whose bounds, interpolated linearly
// in z, pass every corner (a frustum of two parallel rectangles has those sections); its volume
// is the prismatoid's, h / 6 (A0 + A1 + 4 A_mid). With the box and random starts alone the fit
// ended 1.08 x above it (1.224 x the hull, issue 4).
TEST(FitOptimizer, FingerIsAtMostItsFrustum) {
  const double z0 = kFingerBase.lo.z();
  const double z1 = kFingerBlade.hi.z();
  Vec3 lo = kFingerBase.lo;  // the bottom rectangle's bounds (x, y), widened corner by corner
  Vec3 hi = kFingerBase.hi;
  for (const Vec3& p : finger(Eigen::Matrix3d::Identity())) {
    const double t = (p.z() - z0) / (z1 - z0);  // 0 at the bottom, 1 at the top
    if (t >= 1.0) continue;
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], (p[k] - t * kFingerBlade.lo[k]) / (1 - t));
      hi[k] = std::max(hi[k], (p[k] - t * kFingerBlade.hi[k]) / (1 - t));
    }
  }
  const Vec3 top = kFingerBlade.hi - kFingerBlade.lo;
  const Vec3 bottom = hi - lo;
  const double frustum = (z1 - z0) / 6 *
                         (bottom.x() * bottom.y() + top.x() * top.y() +
                          (bottom.x() + top.x()) * (bottom.y() + top.y()));
  Random random(23);
  for (const bool turned : {false, true}) {
    const Eigen::Matrix3d rotation =
        turned ? random.rotation() : Eigen::Matrix3d(Eigen::Matrix3d::Identity());
    const FittedBody body = fit(finger(rotation), 8, 300);
    EXPECT_LE(body.stats.volume, frustum * (1 + 1e-9)) << (turned ? "rotated" : "aligned");
    // At n = 4 the segment frustum's wedge: 1.323 x the hull, 1.465 without it (no closed form).
    const FittedBody four = fit(finger(rotation), 4, 300);
    EXPECT_LE(*four.stats.volume_ratio, 1.33) << (turned ? "rotated" : "aligned");
    std::printf("finger (%s): volume / frustum %.6f, volume / hull %.6f, start %s, %.2f s\n",
                turned ? "rotated" : "aligned", body.stats.volume / frustum,
                *body.stats.volume_ratio, body.stats.best_start.c_str(), body.stats.seconds);
  }
}

TEST(FitOptimizer, FlatAndCollinearBodies) {
  std::vector<Vec3> plate;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) plate.push_back(Vec3(0.1 * i, 0.05 * j, 0.2));
  }
  const FittedBody flat = fit(plate, 4, 50);
  EXPECT_EQ(flat.stats.dimension, 2);
  EXPECT_EQ(flat.stats.hull_vertices, 4u);
  EXPECT_EQ(flat.shape.radius(), 0.0);
  EXPECT_FALSE(flat.stats.volume_ratio.has_value());
  const FittedBody flat1 = fit(plate, 1, 50);  // one point: the plate's circumscribed sphere
  EXPECT_NEAR(flat1.shape.radius(), 0.5 * std::hypot(0.4, 0.2), 1e-7);

  std::vector<Vec3> line;
  // Dyadic coordinates, so the points are exactly collinear.
  for (int i = 0; i <= 10; ++i)
    line.push_back(Vec3(0.125, 0.25, 0.5) + i * Vec3(0.0625, 0.125, -0.25));
  const FittedBody segment = fit(line, 4, 50);
  EXPECT_EQ(segment.stats.dimension, 1);
  EXPECT_EQ(segment.stats.points, 2);
  EXPECT_LE(segment.shape.radius(), 1e-15);
}

TEST(FitOptimizer, ResultIsBitIdenticalForAnyThreadCount) {
  Random random(21);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 300; ++i)
    cloud.push_back(Vec3(0.3, 0.1, 0.1).cwiseProduct(random.inBox(1.0)));
  const FittedBody one = fit(cloud, 4, 200, 1);
  for (int threads : {2, 3}) {
    const FittedBody many = fit(cloud, 4, 200, threads);
    EXPECT_EQ(many.shape.points(), one.shape.points());
    EXPECT_EQ(many.shape.radius(), one.shape.radius());
    EXPECT_EQ(many.stats.slp_iterations, one.stats.slp_iterations);
  }
}

TEST(FitOptimizer, EveryFitContainsEveryVertexExactly) {
  Random random(4);
  for (int n : {1, 2, 3, 5}) {
    std::vector<Vec3> cloud;
    for (int i = 0; i < 150; ++i) cloud.push_back(random.inBox(0.2));
    const FittedBody body = fit(cloud, n, 50);
    const ValidationResult check = validateExact(body.shape.points(), body.shape.radius(), cloud);
    EXPECT_EQ(check.violations, 0u) << "n = " << n;
    // The SLP result is never worse than the best initial guess.
    EXPECT_LE(body.stats.volume, body.stats.initial_volume * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace ssch::fit
