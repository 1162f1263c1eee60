// Tests of the fitter's preprocessing (hull vertices) and of its exact validation, the promise
// that a fitted body contains every vertex of its mesh.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "oracle/brute_force_distance.hpp"
#include "oracle/exact_distance.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/validation.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using test::Random;

double below(double x) {
  return std::nextafter(x, 0.0);
}
double above(double x) {
  return std::nextafter(x, std::numeric_limits<double>::infinity());
}

TEST(FitHullPoints, TessellatedBoxKeepsItsEightCorners) {
  std::vector<Vec3> mesh;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      for (int k = 0; k <= 4; ++k) {
        if (i % 4 && j % 4 && k % 4) continue;  // surface grid only
        mesh.push_back(Vec3(0.25 * i, 0.5 * j, 0.125 * k));
        mesh.push_back(Vec3(0.25 * i, 0.5 * j, 0.125 * k));  // duplicates are dropped
      }
    }
  }
  const BodyPoints body = prepareBody(mesh, "box");
  EXPECT_EQ(body.vertices.size(), mesh.size() / 2);
  EXPECT_EQ(body.hull.size(), 8u);
  EXPECT_EQ(body.dimension, 3);
  EXPECT_NEAR(body.hull_volume, 1.0 * 2.0 * 0.5, 1e-12);
}

TEST(FitHullPoints, FlatCollinearAndDegenerateInputs) {
  // A hexagon with points inside and on its edges, in a tilted plane.
  std::vector<Vec3> flat;
  // Dyadic coordinates, so the points are exactly coplanar.
  const Vec3 o(0.125, 0.25, 0.5), u(1, 0, 1), v(0, 1, 0);
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3;
    flat.push_back(o + std::round(4 * std::cos(a)) * u + std::round(4 * std::sin(a)) * v);
  }
  flat.push_back(o);
  flat.push_back(o + 0.5 * (flat[0] - o) + 0.5 * (flat[1] - o));
  const BodyPoints polygon = prepareBody(flat, "flat");
  EXPECT_EQ(polygon.dimension, 2);
  EXPECT_EQ(polygon.hull.size(), 6u);
  EXPECT_EQ(polygon.hull_volume, 0.0);

  std::vector<Vec3> line;
  for (int i = 0; i < 7; ++i) line.push_back(Vec3(1, 2, 3) + (i % 4) * Vec3(0.5, -1, 2));
  const BodyPoints segment = prepareBody(line, "line");
  EXPECT_EQ(segment.dimension, 1);
  ASSERT_EQ(segment.hull.size(), 2u);
  EXPECT_EQ(segment.hull[0], Vec3(1, 2, 3));
  EXPECT_EQ(segment.hull[1], Vec3(2.5, -1, 9));

  const std::vector<Vec3> same(5, Vec3(1, 1, 1));
  EXPECT_THROW(prepareBody(same, "same"), InputError);
  EXPECT_THROW(prepareBody({}, "none"), InputError);
  const std::vector<Vec3> nan = {Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0)};
  EXPECT_THROW(prepareBody(nan, "nan"), InputError);
  const std::vector<Vec3> huge = {Vec3(0, 0, 0), Vec3(0, 2e9, 0)};
  EXPECT_THROW(prepareBody(huge, "huge"), InputError);
}

TEST(FitValidation, DecidesBoundaryCasesExactly) {
  // A point at distance exactly 5 from a segment (3-4-5), and its neighbours.
  const std::vector<Vec3> segment = {Vec3(0, 0, 0), Vec3(2, 0, 0)};
  EXPECT_TRUE(containsExactly(segment, 5.0, Vec3(1, 3, 4)));
  EXPECT_FALSE(containsExactly(segment, below(5.0), Vec3(1, 3, 4)));
  EXPECT_FALSE(containsExactly(segment, 5.0, Vec3(1, above(3.0), 4)));
  // Beyond an end point, and inside a tetrahedron with r = 0 (on a face, and just outside).
  EXPECT_TRUE(containsExactly(segment, 5.0, Vec3(5, 0, 4)));
  EXPECT_FALSE(containsExactly(segment, 5.0, Vec3(5, above(0.0), 4)));
  const std::vector<Vec3> tetra = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  EXPECT_TRUE(containsExactly(tetra, 0.0, Vec3(0.25, 0.25, 0.5)));
  EXPECT_TRUE(containsExactly(tetra, 0.0, Vec3(0.1, 0.2, 0.3)));
  EXPECT_FALSE(containsExactly(tetra, 0.0, Vec3(0.25, 0.25, above(0.5))));

  const std::vector<Vec3> vertices = {Vec3(1, 3, 4), Vec3(5, 0, 4), Vec3(1, 0, 0)};
  const ValidationResult ok = validateExact(segment, 5.0, vertices);
  EXPECT_EQ(ok.violations, 0u);
  EXPECT_EQ(ok.radius, 5.0);
  EXPECT_EQ(ok.max_excess, 0.0);
  const ValidationResult raised = validateExact(segment, 4.0, vertices);
  EXPECT_EQ(raised.violations, 2u);
  EXPECT_EQ(raised.radius, 5.0);  // the smallest double containing both
  EXPECT_EQ(raised.max_excess, 1.0);
}

TEST(FitValidation, SmallestDoubleRadiusForAnIrrationalDistance) {
  // d = sqrt(2): the fix must be the double just above sqrt(2) (sqrt(2) is irrational).
  const std::vector<Vec3> point = {Vec3(0, 0, 0)};
  const std::vector<Vec3> vertex = {Vec3(1, 1, 0)};
  const ValidationResult check = validateExact(point, 1.0, vertex);
  ASSERT_EQ(check.violations, 1u);
  EXPECT_TRUE(containsExactly(point, check.radius, vertex[0]));
  EXPECT_FALSE(containsExactly(point, below(check.radius), vertex[0]));
  EXPECT_NEAR(check.radius, std::sqrt(2.0), 1e-15);
}

// Distances whose square is outside the double range: d2 ~ 1e-600 rounds to 0, and the fix used
// to step up from 0 one ulp at a time (a URDF mesh scale of 1e-300 hung ssch-fit). Each radius
// must still be the smallest double that contains the vertex, found at once.
TEST(FitValidation, SmallestDoubleRadiusForDistancesBelowTheDoubleRange) {
  for (const double scale : {1e-300, 1e-200, 1e-170, 3e-160}) {
    const std::vector<Vec3> point = {Vec3(0, 0, 0)};
    const std::vector<Vec3> vertex = {Vec3(scale, scale, 0)};
    const auto start = std::chrono::steady_clock::now();
    const ValidationResult check = validateExact(point, 0.0, vertex);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
    ASSERT_EQ(check.violations, 1u) << scale;
    EXPECT_TRUE(containsExactly(point, check.radius, vertex[0])) << scale;
    EXPECT_FALSE(containsExactly(point, below(check.radius), vertex[0])) << scale;
    EXPECT_NEAR(check.radius / scale, std::sqrt(2.0), 1e-12) << scale;
  }
}

TEST(FitValidation, AgreesWithABruteForceDistanceOnDegenerateSets) {
  Random random(17);
  int decided = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec3> p;
    const int n = random.integer(1, 6);
    for (int i = 0; i < n; ++i) p.push_back(random.inBox(1.0));
    if (trial % 3 == 1) p.push_back(p[0]);  // a repeated point
    if (trial % 3 == 2) {                   // a flat set: every point in the plane z = 0.25
      for (Vec3& q : p) q.z() = 0.25;
    }
    const Vec3 x = random.inBox(2.0);
    const double d = oracle::bruteForcePointHullDistance(p, x);
    if (d < 1e-3) continue;
    EXPECT_TRUE(containsExactly(p, d * (1 + 1e-12), x)) << trial;
    EXPECT_FALSE(containsExactly(p, d * (1 - 1e-12), x)) << trial;
    ++decided;
  }
  EXPECT_GT(decided, 200);
}

// (d) A fitted body whose radius is shrunk by 1e-9 (relative) is caught, and the fix passes.
TEST(FitValidation, CatchesABodyShrunkByOneInABillion) {
  Random random(13);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 2000; ++i) {
    cloud.push_back(Vec3(0.2, 0.08, 0.05).cwiseProduct(random.inBox(1.0)) + Vec3(0.4, 0.1, -0.3));
  }
  FitOptions options;
  options.points = 4;
  options.restarts = 100;
  options.threads = 2;
  const FittedBody body = fitBody(prepareBody(cloud, "cloud"), "cloud", options);
  const std::vector<Vec3>& p = body.shape.points();
  const double r = body.shape.radius();
  EXPECT_EQ(validateExact(p, r, cloud).violations, 0u);

  const double shrunk = r * (1.0 - 1e-9);
  const ValidationResult check = validateExact(p, shrunk, cloud);
  EXPECT_GE(check.violations, 1u);
  EXPECT_GT(check.max_excess, 0.5e-9 * r);
  EXPECT_LE(check.max_excess, 1.0e-9 * r * (1 + 1e-6));
  EXPECT_GT(check.radius, shrunk);
  EXPECT_LE(check.radius, r);  // r contained everything, the fix is the smallest such double
  EXPECT_EQ(validateExact(p, check.radius, cloud).violations, 0u);
  EXPECT_GE(validateExact(p, below(check.radius), cloud).violations, 1u);
  std::printf("shrunk by 1e-9: %zu violations, max excess %.3e (r = %.6e), %zu exact decisions\n",
              check.violations, check.max_excess, r, check.exact_decisions);
}

// The promise at every size and place, checked by an independent oracle (CGAL's exact point-hull
// distance, exact_distance.hpp): bodies from 2 micrometres to 32 km across, at the origin and a
// thousand sizes away from it, round, flat to 1e-9 of their size and needle-thin, fit at n = 1
// and 4 to SSCHs that contain every vertex. The scales are powers of two, so a scaled body is
// the exact copy of the unit one: its fit, scaled back, must be the unit body's fit (no absolute
// tolerance anywhere). At the offset the copy is only rounded, so its volume must agree to 1e-6
// plus what that rounding does to the body's thinnest extent.
TEST(FitValidation, FitsContainEveryVertexAtAnySizeAndPlace) {
  Random random(31);
  const std::vector<std::vector<Vec3>> shapes = [&] {
    std::vector<Vec3> round, flat, needle;
    for (int i = 0; i < 30; ++i) {
      const Vec3 q = random.inBox(1.0);
      round.push_back(q);
      flat.push_back(q.cwiseProduct(Vec3(1.0, 0.7, 1e-9)));
      needle.push_back(q.cwiseProduct(Vec3(1.0, 1e-4, 1e-4)));
    }
    return std::vector<std::vector<Vec3>>{round, flat, needle};
  }();
  const char* const names[] = {"round", "flat", "needle"};
  const double thinness[] = {1.0, 1e-9, 1e-4};
  int checked = 0;
  for (std::size_t shape = 0; shape < shapes.size(); ++shape) {
    for (const int n : {1, 4}) {
      FitOptions options;
      options.points = n;
      options.restarts = 10;
      options.slp.max_iterations = 10;  // containment is the validation's, however far SLP got
      options.threads = 1;
      const FittedBody unit = fitBody(prepareBody(shapes[shape], "unit"), "unit", options);
      for (const int exponent : {-20, 14}) {
        const double scale = std::ldexp(1.0, exponent);
        for (const double offset : {0.0, 1000.0}) {
          std::vector<Vec3> body;
          for (const Vec3& q : shapes[shape]) body.push_back(scale * (q + Vec3(offset, 0, 0)));
          const FittedBody fit = fitBody(prepareBody(body, "body"), "body", options);
          const std::string what = std::string(names[shape]) + " n " + std::to_string(n) +
                                   " scale 2^" + std::to_string(exponent) + " offset " +
                                   std::to_string(offset);
          const std::vector<Vec3>& points = fit.shape.points();
          const double r = fit.shape.radius();
          ASSERT_TRUE(std::isfinite(r)) << what;
          for (const Vec3& q : body) {
            EXPECT_LE(oracle::exactHullDistanceDetail(points, {q}).up, r) << what;
            ++checked;
          }
          if (offset == 0.0) {
            EXPECT_EQ(r, scale * unit.shape.radius()) << what;
            for (std::size_t k = 0; k < points.size(); ++k)
              EXPECT_EQ(points[k], scale * unit.shape.points()[k]) << what;
          } else {  // the copy's coordinates are rounded to ulp(1000): relative to the body's
                    // thinnest extent, that changes its shape by up to 1e-13 / thinness
            EXPECT_NEAR(fit.stats.volume / (scale * scale * scale), unit.stats.volume,
                        (1e-6 + 1e-13 / thinness[shape]) * unit.stats.volume)
                << what;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 2 * 2 * 2 * 30);
}

TEST(FitValidation, FitBlockRecordsTheValidation) {
  Random random(2);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 100; ++i) cloud.push_back(random.inBox(0.1));
  FitOptions options;
  options.restarts = 20;
  const FittedBody body = fitBody(prepareBody(cloud, "cloud.stl"), "cloud.stl", options);
  const nlohmann::json fit = fitJson(body.stats);
  for (const char* key : {"source", "vertices", "hull_vertices", "points", "radius", "volume",
                          "hull_volume", "volume_ratio", "validated", "max_excess", "optimizer",
                          "restarts", "slp_iterations", "seconds"}) {
    EXPECT_TRUE(fit.contains(key)) << key;
  }
  EXPECT_EQ(fit["validated"], "exact");
  EXPECT_EQ(fit["optimizer"], "slp");
  EXPECT_EQ(fit["vertices"], 100);
  EXPECT_EQ(fit["radius"], body.shape.radius());
  EXPECT_GE(fit["volume_ratio"].get<double>(), 1.0);
  std::set<std::string> used;
  EXPECT_EQ(uniqueName("arm", used), "arm");
  EXPECT_EQ(uniqueName("arm", used), "arm_2");
  EXPECT_EQ(uniqueName("arm", used), "arm_3");
  EXPECT_EQ(uniqueName("", used), "body");
}

}  // namespace
}  // namespace ssch::fit
