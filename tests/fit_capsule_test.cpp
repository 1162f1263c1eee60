// The fitter against the optimal capsule (issue 4, "Against the optimal capsule"): at n = 2 the
// fitted volume never exceeds that of the optimal capsule computed independently (oracle/capsule,
// NLopt SLSQP from several starts on closed-form point-segment distances), and at n >= 3 neither
// (a capsule is an SSCH with more points on its segment). The oracle itself is checked first on
// capsules and on a PCA capsule.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "oracle/capsule.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/primitive_mesh.hpp"
#include "ssch/fit/slp_optimizer.hpp"
#include "ssch/fit/validation.hpp"
#include "support/source_dir.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using test::Random;

/// Points on the surface of the capsule [a, b], radius R: rings on the cylinder and both caps.
std::vector<Vec3> capsuleSurface(const Vec3& a, const Vec3& b, double radius) {
  const Vec3 axis = (b - a).normalized();
  const Vec3 u = axis.unitOrthogonal();
  const Vec3 v = axis.cross(u);
  std::vector<Vec3> out;
  for (int ring = -6; ring <= 16; ++ring) {
    // rings -6..-1 on a's cap, 0..10 on the cylinder, 11..16 on b's cap
    Vec3 centre = a;
    double along = 0.0;
    double across = 1.0;
    if (ring < 0 || ring > 10) {
      const double theta = 0.5 * std::numbers::pi * (ring < 0 ? -ring : ring - 10) / 7.0;
      along = (ring < 0 ? -1.0 : 1.0) * std::sin(theta);
      across = std::cos(theta);
      centre = ring < 0 ? a : b;
    } else {
      centre = a + (b - a) * (ring / 10.0);
    }
    for (int k = 0; k < 24; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 24;
      out.push_back(centre +
                    radius * (along * axis + across * (std::cos(phi) * u + std::sin(phi) * v)));
    }
  }
  out.push_back(a - radius * axis);
  out.push_back(b + radius * axis);
  return out;
}

double capsuleVolume(double length, double radius) {
  return std::numbers::pi * radius * radius * length +
         4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

TEST(CapsuleOracle, RecoversCapsulesAndBeatsThePcaCapsule) {
  Random random(17);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec3 a = random.inBox(0.3);
    const Vec3 b = a + random.uniform(0.05, 0.5) * random.onSphere();
    const double radius = random.uniform(0.02, 0.1);
    const std::vector<Vec3> points = capsuleSurface(a, b, radius);
    const oracle::Capsule best = oracle::optimalCapsule(points);
    const double truth = capsuleVolume((b - a).norm(), radius);
    // The points lie on the true capsule, so the optimum is at most its volume, and the
    // tessellation (24 around, 7 rings per cap) loses well under 3%.
    EXPECT_LE(best.volume(), truth * (1 + 1e-9)) << trial;
    EXPECT_GT(best.volume(), 0.97 * truth) << trial;
    EXPECT_LE(oracle::largestSegmentDistance(points, best.a, best.b), best.radius) << trial;
    const oracle::Capsule pca = oracle::pcaCapsule(points);
    EXPECT_LE(oracle::largestSegmentDistance(points, pca.a, pca.b), pca.radius) << trial;
    EXPECT_GE(pca.volume(), best.volume() * (1 - 1e-9)) << trial;
  }
}

/// Test clouds: boxes, ellipsoid surfaces and rods of random proportions and orientations.
std::vector<std::vector<Vec3>> clouds(int count, std::uint64_t seed) {
  Random random(seed);
  std::vector<std::vector<Vec3>> out;
  for (int c = 0; c < count; ++c) {
    const Eigen::Matrix3d rotation = random.rotation();
    const Vec3 axes(random.uniform(0.02, 0.3), random.uniform(0.02, 0.1),
                    random.uniform(0.02, 0.1));
    std::vector<Vec3> cloud;
    for (int i = 0; i < 120; ++i) {
      const Vec3 local = c % 2 ? random.inBox(1.0) : Vec3(random.onSphere());
      cloud.push_back(rotation * axes.cwiseProduct(local) + random.inBox(0.01));
    }
    out.push_back(std::move(cloud));
  }
  return out;
}

std::vector<std::vector<Vec3>> humanoidMeshes() {
  const std::filesystem::path dir = ssch::test::sourceDir() / "data" / "humanoid" / "meshes";
  std::vector<std::vector<Vec3>> out;
  for (const char* name : {"arm3.stl", "hand.obj", "head.obj", "torso1.stl"}) {
    if (std::filesystem::exists(dir / name)) out.push_back(loadMesh(dir / name).vertices());
  }
  return out;
}

/// The fit at each n of `ns` on `vertices` is at most the optimal capsule (within 1e-6, the two
/// optimizers' tolerances), at most the fit at n = 2 for n >= 3 (the fewer-points start; within
/// 1e-12, the exact validation's rounding-level raise of r) and contains every vertex exactly;
/// returns the largest fitted volume over the capsule's.
double worstAgainstCapsule(const std::vector<Vec3>& vertices, std::initializer_list<int> ns,
                           const std::string& label, FitOptions options = {}) {
  const BodyPoints body = prepareBody(vertices, label);
  const double capsule = oracle::optimalCapsule(vertices).volume();
  double two = 0.0;
  double worst = 0.0;
  for (int n : ns) {  // 2 first
    options.points = n;
    const FittedBody fit = fitBody(body, label, options);
    if (n == 2) two = fit.stats.volume;
    EXPECT_LE(fit.stats.volume, capsule * (1 + 1e-6)) << label << " n = " << n;
    EXPECT_LE(fit.stats.volume, two * (1 + 1e-12)) << label << " n = " << n;
    EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), vertices).violations, 0u)
        << label << " n = " << n;
    worst = std::max(worst, fit.stats.volume / capsule);
  }
  return worst;
}

FitOptions quickOptions() {
  FitOptions options;
  options.restarts = 50;
  options.threads = 2;
  return options;
}

TEST(FitAgainstOptimalCapsule, NeverLargerAtTwoPointsAndAbove) {
  double worst = 0.0;
  int k = 0;
  for (const std::vector<Vec3>& cloud : clouds(6, 23)) {  // 120 points each; n = 8 on one
    const std::string label = "cloud " + std::to_string(k);
    worst =
        std::max(worst, k++ < 1 ? worstAgainstCapsule(cloud, {2, 3, 4, 8}, label, quickOptions())
                                : worstAgainstCapsule(cloud, {2, 3, 4}, label, quickOptions()));
  }
  const std::vector<std::vector<Vec3>> meshes = humanoidMeshes();  // 72 to 1352 hull vertices
  ASSERT_FALSE(meshes.empty());
  for (const std::vector<Vec3>& mesh : meshes) {
    worst = std::max(
        worst, worstAgainstCapsule(mesh, {2, 3, 4}, "mesh " + std::to_string(k++), quickOptions()));
  }
  std::printf("%d bodies: largest fitted volume / optimal capsule at n = 2, 3, 4, 8: %.9f\n", k,
              worst);
}

/// Cubes: ur5's ee_link (a 1 cm cube, 8 corners) once fitted 3.08% above the optimal capsule at
/// n = 2: the SLP from random picks of two corners ends at the circumscribed sphere (2.7207 x the
/// cube; a local minimum: along a space diagonal any capsule is larger), while the optimal
/// capsule lies along a face normal (2.6395 x the cube, length 0.381, radius 0.772 x the side).
/// Also rotated, slightly unequal and jittered cubes.
TEST(FitAgainstOptimalCapsule, NeverLargerOnCubes) {
  std::vector<std::vector<Vec3>> cubes{boxVertices(Vec3(0.01, 0.01, 0.01))};
  Random random(41);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d rotation = random.rotation();
    const Vec3 sides(random.uniform(0.95, 1.05), random.uniform(0.95, 1.05),
                     random.uniform(0.95, 1.05));
    std::vector<Vec3> cube;
    for (const Vec3& corner : boxVertices(0.2 * sides)) {
      cube.push_back(rotation * corner + random.inBox(k % 2 ? 1e-4 : 0.0) + Vec3(0.3, -0.1, 0.2));
    }
    cubes.push_back(std::move(cube));
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < cubes.size(); ++k) {
    worst = std::max(worst, worstAgainstCapsule(cubes[k], {2, 3, 4, 8}, "cube " + std::to_string(k),
                                                quickOptions()));
  }
  std::printf("%zu cubes: largest fitted volume / optimal capsule at n = 2, 3, 4, 8: %.9f\n",
              cubes.size(), worst);
}

/// The ee_link cube and the sphere start's split: the SLP from the minimum sphere's centre
/// doubled stays at the circumscribed sphere, 3.08% above the optimal capsule (at two coincident
/// points every distance gradient goes to one of them, so the LP sees no symmetric stretch: the
/// defect, shown so the test is known to detect it); split into a short segment along an axis,
/// it reaches the optimal capsule, and so does the whole fit. (With 1000 restarts the random
/// picks used to end at the sphere too, in the cube's CAD frame; in the fit's canonical frame,
/// canonical_frame.hpp, they reach the capsule.)
TEST(FitAgainstOptimalCapsule, SphereStartReachesTheCubesCapsule) {
  const std::vector<Vec3> cube = boxVertices(Vec3(0.01, 0.01, 0.01));
  const BodyPoints body = prepareBody(cube, "ee_link");
  const double capsule = oracle::optimalCapsule(cube).volume();
  const double sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(0.005 * std::sqrt(3.0), 3);
  const FitObjective objective(body.hull);
  const Vec3 centre = Vec3::Zero();  // the cube's (and its minimum sphere's) centre
  const double doubled = optimizeSlp(objective, {centre, centre}, SlpOptions{}).volume;
  EXPECT_NEAR(doubled / sphere, 1.0, 1e-9);
  EXPECT_GT(doubled, 1.03 * capsule);
  const Vec3 offset(1e-3 * objective.scale(), 0.0, 0.0);
  const double split =
      optimizeSlp(objective, {centre - offset, centre + offset}, SlpOptions{}).volume;
  EXPECT_LE(split, capsule * (1 + 1e-6));
  FitOptions options;
  options.points = 2;
  options.threads = 1;
  options.box_starts = false;
  const FittedBody fit = fitBody(body, "ee_link", options);
  EXPECT_LE(fit.stats.volume, capsule * (1 + 1e-6));
  std::printf(
      "ee_link at n = 2 / optimal capsule: %.9f from the doubled sphere, %.9f split, %.9f fitted "
      "(best start: %s)\n",
      doubled / capsule, split / capsule, fit.stats.volume / capsule, fit.stats.best_start.c_str());
}

}  // namespace
}  // namespace ssch::fit
