// The canonical frame (canonical_frame.hpp) and the fit's independence of the body's orientation
// (issue 4): a body and rigidly moved or mirrored copies of it fit to the same volume, and every
// fit contains every vertex of its copy (exact check).
#include "ssch/fit/canonical_frame.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "fit_support/robot_bodies.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/validation.hpp"
#include "support/source_dir.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using ssch::test::Random;

struct Isometry {
  Eigen::Matrix3d matrix;  ///< orthogonal; a reflection if its determinant is -1
  Vec3 shift;
};

/// A random rotation, composed with a mirror in a random plane for odd `k`, and a shift.
Isometry isometry(Random& random, int k) {
  Isometry t{random.rotation(), random.inBox(1.0)};
  if (k % 2 == 1) {
    const Vec3 normal = random.onSphere();
    t.matrix = (Eigen::Matrix3d::Identity() - 2.0 * normal * normal.transpose()) * t.matrix;
  }
  return t;
}

std::vector<Vec3> moved(const std::vector<Vec3>& points, const Isometry& t) {
  std::vector<Vec3> out;
  for (const Vec3& p : points) out.push_back(t.matrix * p + t.shift);
  return out;
}

/// Points on an ellipsoid with distinct axes, turned: no symmetry, strictly convex.
std::vector<Vec3> ellipsoidCloud(Random& random, int count) {
  const Vec3 axes(random.uniform(0.1, 0.4), random.uniform(0.1, 0.4), random.uniform(0.1, 0.4));
  std::vector<Vec3> out;
  for (int k = 0; k < count; ++k) out.push_back(random.onSphere().cwiseProduct(axes));
  return out;
}

/// A cube's corners: equal eigenvalues, the isotropic case.
std::vector<Vec3> cube() {
  std::vector<Vec3> out;
  for (int c = 0; c < 8; ++c)
    out.emplace_back(c & 1 ? 0.1 : -0.1, c & 2 ? 0.1 : -0.1, c & 4 ? 0.1 : -0.1);
  return out;
}

/// A regular hexagonal prism: two equal eigenvalues.
std::vector<Vec3> prism() {
  std::vector<Vec3> out;
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3.0;
    for (const double z : {-0.2, 0.2}) out.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), z);
  }
  return out;
}

double largestNorm(const std::vector<Vec3>& points) {
  double largest = 0.0;
  for (const Vec3& p : points) largest = std::max(largest, p.norm());
  return largest;
}

// Moved and mirrored copies have the same canonical points, in the same order, up to rounding;
// with symmetric bodies (cube, prism, both with equal eigenvalues) the frame differs between the
// copies by a symmetry of the body, which leaves the point set the same.
TEST(CanonicalFrame, CopiesInAnyOrientationHaveTheSameCanonicalPoints) {
  Random random(41);
  std::vector<std::vector<Vec3>> bodies{cube(), prism(), {Vec3(0, 0, 0), Vec3(0.3, 0.1, 0)}};
  for (int k = 0; k < 6; ++k) bodies.push_back(ellipsoidCloud(random, 40));
  for (const std::vector<Vec3>& body : bodies) {
    const std::vector<Vec3> reference = canonicalPoints(canonicalFrame(body), body);
    const double size = largestNorm(reference);
    for (int k = 0; k < 8; ++k) {
      const std::vector<Vec3> copy = moved(body, isometry(random, k));
      const CanonicalFrame frame = canonicalFrame(copy);
      EXPECT_LE((frame.axes * frame.axes.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
      const std::vector<Vec3> points = canonicalPoints(frame, copy);
      ASSERT_EQ(points.size(), reference.size());
      for (std::size_t j = 0; j < points.size(); ++j) {
        EXPECT_LE((points[j] - reference[j]).norm(), 1e-12 * size)
            << "body of " << body.size() << " points, copy " << k << ", point " << j;
      }
      for (std::size_t j = 0; j < copy.size(); ++j) {  // the map back is the inverse
        EXPECT_LE((frame.fromFrame(frame.toFrame(copy[j])) - copy[j]).norm(), 1e-14 * 4.0);
      }
    }
  }
}

/// The search sees bit-identical canonical targets for every copy (canonicalPoints snaps them), so
/// it returns the same points; what differs is the map back (rounding, ~1e-15 relative) and the
/// validation's raise of r, which covers the original vertices, up to half a snap quantum (2^-30
/// of the size) away from their snapped targets: a volume change of at most about
/// area x 1e-9 size, i.e. 1e-9 x size/thickness relative. 1e-7 allows size/thickness up to 100;
/// measured: at most 9e-10 (icub's l_lower_leg at n = 2), mostly below 1e-14. Without the snap
/// the SLP, which often stops at its iteration cap, spreads them by up to 1.6e-3.
constexpr double kTolerance = 1e-7;

struct Specimen {
  std::string name;
  std::vector<Vec3> vertices;
};

/// Fits `body` and `copies` moved and mirrored copies at each n; the volumes' relative spread
/// must stay within `tolerance`, and each fit must contain its copy's every vertex (exactly).
void expectOrientationFree(const Specimen& body, Random& random, int copies, double tolerance) {
  FitOptions options;
  options.restarts = 100;
  options.slp_starts = 2;
  options.threads = 2;
  for (const int n : {3, 8}) {
    options.points = n;
    double lo = INFINITY;
    double hi = 0.0;
    for (int k = -1; k < copies; ++k) {
      const std::vector<Vec3> vertices =
          k < 0 ? body.vertices : moved(body.vertices, isometry(random, k));
      const BodyPoints points = prepareBody(vertices, body.name);
      const FittedBody fit = fitBody(points, body.name, options);
      lo = std::min(lo, fit.stats.volume);
      hi = std::max(hi, fit.stats.volume);
      const ValidationResult check =
          validateExact(fit.shape.points(), fit.shape.radius(), points.vertices);
      EXPECT_EQ(check.violations, 0u) << body.name << " copy " << k << " n = " << n;
    }
    std::printf("%s n = %d: volumes within %.2e relative\n", body.name.c_str(), n, hi / lo - 1.0);
    EXPECT_LE(hi / lo - 1.0, tolerance) << body.name << " n = " << n;
  }
}

TEST(FitOrientation, RandomBodiesFitToTheSameVolumeInAnyOrientation) {
  Random random(43);
  std::vector<Specimen> bodies{{"cube", cube()}, {"prism", prism()}};
  for (int k = 0; k < 3; ++k) {
    bodies.push_back({"ellipsoid " + std::to_string(k), ellipsoidCloud(random, 60)});
  }
  for (const Specimen& body : bodies) expectOrientationFree(body, random, 3, kTolerance);
}

TEST(FitOrientation, RobotLinksFitToTheSameVolumeInAnyOrientation) {
  namespace fs = std::filesystem;
  const fs::path dir = test::robotsDir(ssch::test::sourceDir());
  Random random(47);
  int found = 0;
  for (const auto& [robot, link] : std::vector<std::pair<std::string, std::string>>{
           {"panda", "panda_leftfinger"}, {"icub", "l_foot"}, {"icub", "l_lower_leg"}}) {
    if (!fs::exists(dir / robot / "robot.urdf")) continue;
    for (const test::RobotBody& b : test::loadRobotBodies(dir / robot, robot)) {
      if (b.link != link) continue;
      ++found;
      expectOrientationFree({robot + "/" + link, b.vertices}, random, 2, kTolerance);
    }
  }
  if (found == 0) GTEST_SKIP() << dir << " has none of the links";
}

// A real mirror pair: panda's right finger is its left one's mesh turned by pi about z (URDF
// origin); they used to fit 1.136 vs 1.265 x the hull at n = 8 (docs/fit-benchmark.md).
TEST(FitOrientation, PandaFingersFitToTheSameVolume) {
  namespace fs = std::filesystem;
  const fs::path dir = test::robotsDir(ssch::test::sourceDir());
  if (!fs::exists(dir / "panda" / "robot.urdf"))
    GTEST_SKIP() << dir / "panda"
                 << " is absent";
  std::vector<std::vector<Vec3>> fingers;
  for (const test::RobotBody& b : test::loadRobotBodies(dir / "panda", "panda")) {
    if (b.link == "panda_leftfinger" || b.link == "panda_rightfinger")
      fingers.push_back(b.vertices);
  }
  ASSERT_EQ(fingers.size(), 2u);
  FitOptions options;
  options.points = 8;
  options.restarts = 100;
  options.slp_starts = 2;
  options.threads = 2;
  const double left = fitBody(prepareBody(fingers[0], "left"), "left", options).stats.volume;
  const double right = fitBody(prepareBody(fingers[1], "right"), "right", options).stats.volume;
  EXPECT_NEAR(left, right, kTolerance * left);
}

// Two hull vertices closer than the snap quantum (about 2e-10 here) merge into one target: an
// octahedron's bottom corner split into two 2e-11 apart has 7 hull vertices but 6 targets, so
// n = 6 takes the targets themselves (mapped back), and the validation raises r to contain the
// seventh vertex.
TEST(FitOrientation, HullVerticesCloserThanTheSnapMerge) {
  const std::vector<Vec3> vertices{Vec3(0.1, 0, 0),      Vec3(-0.1, 0, 0), Vec3(0, 0.1, 0),
                                   Vec3(0, -0.1, 0),     Vec3(0, 0, 0.1),  Vec3(1e-11, 0, -0.1),
                                   Vec3(-1e-11, 0, -0.1)};
  const BodyPoints body = prepareBody(vertices, "octahedron");
  ASSERT_EQ(body.hull.size(), 7u);
  EXPECT_EQ(canonicalPoints(canonicalFrame(body.hull), body.hull).size(), 6u);
  FitOptions options;
  options.points = 6;
  options.restarts = 10;
  const FittedBody fit = fitBody(body, "octahedron", options);
  EXPECT_EQ(fit.shape.points().size(), 6u);
  EXPECT_LE(fit.shape.radius(), 2.5e-10);  // the snap moved each target by <= half a quantum
  EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), body.vertices).violations, 0u);
  for (const Vec3& v : vertices) {
    EXPECT_TRUE(containsExactly(fit.shape.points(), fit.shape.radius(), v));
  }
}

}  // namespace
}  // namespace ssch::fit
