// The fitter benchmark's baselines (tests/bench/fit_baselines.hpp) against closed forms on
// meshes whose answer is known: a rotated box (optimal box = the box, minimum sphere = half the
// diagonal), a tessellated sphere (minimum sphere = the sphere) and a tessellated cylinder
// (optimal box = its square prism up to the polygon, PCA capsule = cylinder length and radius).
// The exact containment check is shown to catch what doubles miss: a point 2^-60 outside a
// sphere whose double distance rounds to the radius, and baselines shrunk by one ulp.
#include "bench/fit_baselines.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "test_random.hpp"

namespace ssch::bench {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d someRotation(ssch::test::Random& random) {
  return Eigen::AngleAxisd(random.uniform(0.0, kPi), random.onSphere()).toRotationMatrix();
}

/// The corners and random surface points of the box with the given side lengths, rotated and
/// moved.
std::vector<Vec3> boxMesh(const Vec3& sides, const Eigen::Matrix3d& rotation, const Vec3& shift,
                          ssch::test::Random& random) {
  std::vector<Vec3> local;
  for (int k = 0; k < 8; ++k) {
    local.push_back(0.5 * Vec3(k & 1 ? sides.x() : -sides.x(), k & 2 ? sides.y() : -sides.y(),
                               k & 4 ? sides.z() : -sides.z()));
  }
  for (int k = 0; k < 200; ++k) {
    Vec3 p = 0.5 * sides.cwiseProduct(
                       Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)));
    const int face = random.integer(0, 2);
    p[face] = 0.5 * sides[face] * (random.unit() < 0.5 ? -1.0 : 1.0);
    local.push_back(p);
  }
  std::vector<Vec3> out;
  for (const Vec3& p : local) out.push_back(rotation * p + shift);
  return out;
}

/// Rings of `around` points on the cylinder of radius R and length L about the z axis (z from
/// -L/2 to L/2), rotated and moved.
std::vector<Vec3> cylinderMesh(double radius, double length, int around,
                               const Eigen::Matrix3d& rotation, const Vec3& shift) {
  std::vector<Vec3> out;
  for (int ring = 0; ring <= 4; ++ring) {
    for (int k = 0; k < around; ++k) {
      const double phi = 2.0 * kPi * k / around;
      const Vec3 p(radius * std::cos(phi), radius * std::sin(phi), length * (ring / 4.0 - 0.5));
      out.push_back(rotation * p + shift);
    }
  }
  return out;
}

template <typename Shape>
void expectContainsAll(const Shape& shape, const std::vector<Vec3>& points) {
  for (const Vec3& p : points) ASSERT_TRUE(containsExactly(shape, p)) << p.transpose();
}

TEST(FitBaselines, BoxMeshGivesItsBoxAndHalfDiagonalSphere) {
  ssch::test::Random random(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec3 sides(random.uniform(0.05, 0.5), random.uniform(0.05, 0.5),
                     random.uniform(0.05, 0.5));
    const std::vector<Vec3> mesh = boxMesh(sides, someRotation(random), random.inBox(1.0), random);
    const auto box = optimalBox(mesh);
    EXPECT_NEAR(box.shape.volume(), sides.prod(), 1e-6 * sides.prod()) << trial;
    expectContainsAll(box.shape, mesh);
    const auto sphere = minimumSphere(mesh);
    EXPECT_NEAR(sphere.shape.radius, 0.5 * sides.norm(), 1e-9) << trial;
    EXPECT_NEAR(sphere.shape.volume(), 4.0 / 3.0 * kPi * std::pow(0.5 * sides.norm(), 3),
                1e-8 * sphere.shape.volume());
    expectContainsAll(sphere.shape, mesh);
  }
}

TEST(FitBaselines, SphereMeshGivesItsSphere) {
  ssch::test::Random random(12);
  const Vec3 centre(0.3, -0.2, 0.7);
  const double radius = 0.15;
  std::vector<Vec3> mesh;
  for (int k = 0; k < 3; ++k) {
    mesh.push_back(centre + radius * Vec3::Unit(k));
    mesh.push_back(centre - radius * Vec3::Unit(k));
  }
  for (int k = 0; k < 500; ++k) mesh.push_back(centre + radius * random.onSphere());
  const auto sphere = minimumSphere(mesh);
  EXPECT_NEAR(sphere.shape.radius, radius, 1e-12);
  EXPECT_LE((sphere.shape.center - centre).norm(), 1e-12);
  expectContainsAll(sphere.shape, mesh);
  // The box of a sphere is a cube of side 2R (up to the sampling), never smaller than its
  // six axis points allow along the cube's axes.
  const auto box = optimalBox(mesh);
  EXPECT_LE(box.shape.volume(), 8.0 * radius * radius * radius * (1.0 + 1e-9));
  EXPECT_GE(box.shape.volume(), 0.9 * 8.0 * radius * radius * radius);
  expectContainsAll(box.shape, mesh);
}

TEST(FitBaselines, CylinderMeshGivesPrismAndCapsuleAlongItsAxis) {
  ssch::test::Random random(13);
  const double radius = 0.04;
  const double length = 0.3;
  const int around = 64;
  const std::vector<Vec3> mesh =
      cylinderMesh(radius, length, around, someRotation(random), random.inBox(0.5));
  // The polygon's smallest enclosing rectangle lies between its inscribed circle's square and
  // the circumscribed one's.
  const double inner = 2.0 * radius * std::cos(kPi / around);
  const auto box = optimalBox(mesh);
  EXPECT_LE(box.shape.volume(), 4.0 * radius * radius * length * (1.0 + 1e-9));
  EXPECT_GE(box.shape.volume(), inner * inner * length * (1.0 - 1e-9));
  expectContainsAll(box.shape, mesh);
  const auto capsule = containingCapsule(oracle::pcaCapsule(mesh), mesh);
  EXPECT_NEAR(capsule.shape.radius, radius, 1e-9);
  // The segment end where the rim touches the caps is found through a square root of a small
  // difference, so it is only accurate to about sqrt(eps) R.
  EXPECT_NEAR((capsule.shape.b - capsule.shape.a).norm(), length, 1e-7 * length);
  EXPECT_NEAR(capsule.shape.volume(),
              kPi * radius * radius * length + 4.0 / 3.0 * kPi * std::pow(radius, 3),
              1e-7 * capsule.shape.volume());
  expectContainsAll(capsule.shape, mesh);
}

TEST(FitBaselines, ExactCheckCatchesWhatDoublesRoundAway) {
  // |x|^2 = 1 + 2^-60 rounds to 1 in doubles: inside by a double test, outside exactly.
  const Vec3 x(1.0, std::ldexp(1.0, -30), 0.0);
  ASSERT_EQ(x.squaredNorm(), 1.0);
  const Sphere unit{Vec3::Zero(), 1.0};
  EXPECT_FALSE(containsExactly(unit, x));
  EXPECT_TRUE(containsExactly(unit, Vec3(1.0, 0.0, 0.0)));
  // The capsule and the box see the same point exactly too.
  EXPECT_FALSE(containsExactly(oracle::Capsule{Vec3(-1, 0, 0), Vec3::Zero(), 1.0}, x));
  OrientedBox box;
  box.half = Vec3(1.0, 1.0, 1.0);
  EXPECT_TRUE(containsExactly(box, x));
  EXPECT_FALSE(containsExactly(box, Vec3(std::nextafter(1.0, 2.0), 0.0, 0.0)));
}

TEST(FitBaselines, ShrunkCapsuleIsReportedAndRaisedToTheSmallestContainingRadius) {
  ssch::test::Random random(14);
  std::vector<Vec3> points;
  for (int k = 0; k < 300; ++k) points.push_back(random.inBox(0.2));
  const oracle::Capsule good = containingCapsule(oracle::pcaCapsule(points), points).shape;
  expectContainsAll(good, points);
  oracle::Capsule shrunk = good;
  shrunk.radius = std::nextafter(good.radius, 0.0) * (1.0 - 1e-9);
  const auto raised = containingCapsule(shrunk, points);
  EXPECT_GE(raised.containment.violations, 1u);
  EXPECT_GT(raised.containment.max_excess, 0.0);
  EXPECT_EQ(raised.containment.checked, points.size());
  expectContainsAll(raised.shape, points);
  // The smallest such double: one ulp less misses a point.
  oracle::Capsule below = raised.shape;
  below.radius = std::nextafter(below.radius, 0.0);
  bool misses = false;
  for (const Vec3& p : points) misses = misses || !containsExactly(below, p);
  EXPECT_TRUE(misses);
  EXPECT_EQ(containingCapsule(raised.shape, points).containment.violations, 0u);
  EXPECT_EQ(containingCapsule(raised.shape, points).shape.radius, raised.shape.radius);
}

TEST(FitBaselines, SizesAreTheSmallestContainingDoubles) {
  ssch::test::Random random(15);
  const std::vector<Vec3> mesh =
      boxMesh(Vec3(0.1, 0.2, 0.3), someRotation(random), random.inBox(1.0), random);
  const OrientedBox box = optimalBox(mesh).shape;
  for (int i = 0; i < 3; ++i) {
    OrientedBox smaller = box;
    smaller.half[i] = std::nextafter(box.half[i], 0.0);
    bool misses = false;
    for (const Vec3& p : mesh) misses = misses || !containsExactly(smaller, p);
    EXPECT_TRUE(misses) << i;
  }
  const Sphere sphere = minimumSphere(mesh).shape;
  const Sphere smaller{sphere.center, std::nextafter(sphere.radius, 0.0)};
  bool misses = false;
  for (const Vec3& p : mesh) misses = misses || !containsExactly(smaller, p);
  EXPECT_TRUE(misses);
}

}  // namespace
}  // namespace ssch::bench
