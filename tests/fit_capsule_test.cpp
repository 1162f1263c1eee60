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
#include <numbers>
#include <vector>

#include "oracle/capsule.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/mesh_loader.hpp"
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
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1),
                           random.uniform(-1, 1))
            .normalized()
            .toRotationMatrix();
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

TEST(FitAgainstOptimalCapsule, NeverLargerAtTwoPointsAndAbove) {
  std::vector<std::vector<Vec3>> bodies = clouds(6, 23);
  for (std::vector<Vec3>& mesh : humanoidMeshes()) bodies.push_back(std::move(mesh));
  ASSERT_GE(bodies.size(), 6u);
  double worst = 0.0;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const BodyPoints body = prepareBody(bodies[k], "body");
    const double capsule = oracle::optimalCapsule(bodies[k]).volume();
    for (int n : {2, 3, 4}) {
      FitOptions options;
      options.points = n;
      options.restarts = 50;
      options.threads = 2;
      const FittedBody fit = fitBody(body, "body", options);
      EXPECT_LE(fit.stats.volume, capsule * (1 + 1e-9)) << "body " << k << " n = " << n;
      EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), bodies[k]).violations, 0u);
      if (n == 2) worst = std::max(worst, fit.stats.volume / capsule);
    }
  }
  std::printf("%zu bodies: largest fitted volume / optimal capsule at n = 2: %.9f\n", bodies.size(),
              worst);
}

}  // namespace
}  // namespace ssch::fit
