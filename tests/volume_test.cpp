// Steiner volumes against closed forms and against Monte Carlo with a brute-force membership test.
#include "ssch/volume.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "oracle/brute_force_distance.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

constexpr double kPi = std::numbers::pi;

void expectRelative(double actual, double expected, double tolerance = 1e-12) {
  EXPECT_NEAR(actual, expected, tolerance * std::abs(expected)) << "expected " << expected;
}

TEST(Volume, Sphere) {
  const SschMeasures m = measure({std::vector<Vec3>{{1, 2, 3}}, 0.7});
  EXPECT_EQ(m.dimension, 0);
  expectRelative(m.volume, 4.0 / 3.0 * kPi * std::pow(0.7, 3));
  expectRelative(m.area, 4.0 * kPi * 0.49);
}

TEST(Volume, CapsuleWithRedundantCollinearPoints) {
  const double r = 0.3;
  const double length = 1.7;
  const Vec3 axis = Vec3(1, 2, -2).normalized();
  const std::vector<Vec3> points = {Vec3::Zero(), length * axis, 0.25 * length * axis,
                                    length * axis};
  const SschMeasures m = measure({points, r});
  EXPECT_EQ(m.dimension, 1);
  expectRelative(m.volume, kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r);
  expectRelative(m.area, 2 * kPi * r * length + 4 * kPi * r * r);
}

TEST(Volume, SteinerVolumeAtOtherRadiiIsMeasuresVolume) {
  // steinerVolume(hull measures, r) is what measure() returns at r, bit for bit (the fitter
  // evaluates many radii per hull with it), against a closed form too: the swept unit cube,
  // 1 + 6 r + 3 pi r^2 + 4/3 pi r^3.
  std::vector<Vec3> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1, i >> 1 & 1, i >> 2 & 1);
  const SschMeasures hull = measure({cube, 0.0});
  for (double r : {0.0, 1e-9, 0.01, 0.37, 2.5, 1e3}) {
    EXPECT_EQ(steinerVolume(hull, r), measure({cube, r}).volume) << r;
    expectRelative(steinerVolume(hull, r),
                   1 + 6 * r + 3 * kPi * r * r + 4.0 / 3.0 * kPi * r * r * r);
  }
}

TEST(Volume, SphereSweptBox) {
  const double a = 0.4, b = 0.9, c = 1.3, r = 0.15;
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(i & 1 ? a : 0, i & 2 ? b : 0, i & 4 ? c : 0);
  const SschMeasures m = measure({points, r});
  EXPECT_EQ(m.dimension, 3);
  expectRelative(m.hull_volume, a * b * c);
  expectRelative(m.hull_area, 2 * (a * b + b * c + c * a));
  expectRelative(m.mean_curvature, kPi * (a + b + c));
  expectRelative(m.volume, a * b * c + 2 * (a * b + b * c + c * a) * r + kPi * (a + b + c) * r * r +
                               4.0 / 3.0 * kPi * r * r * r);
}

TEST(Volume, SphereSweptTriangle) {
  const Vec3 p(0.1, 0.2, 0.3), q(1.1, 0.4, -0.2), s(0.3, 1.5, 0.7);
  const double r = 0.2;
  const double area = 0.5 * (q - p).cross(s - p).norm();
  const double perimeter = (q - p).norm() + (s - q).norm() + (p - s).norm();
  // Slab 2 r x area, half cylinders along the edges, a sphere at the corners.
  const double expected =
      2 * r * area + 0.5 * kPi * r * r * perimeter + 4.0 / 3.0 * kPi * r * r * r;
  const SschMeasures flat = measure({std::vector<Vec3>{p, q, s}, r});
  EXPECT_EQ(flat.dimension, 2);
  expectRelative(flat.volume, expected);
  // The rounded midpoint of an edge lies off the plane by an ulp: the hull is a sliver
  // tetrahedron, and its measures must still be those of the triangle.
  const SschMeasures sliver = measure({std::vector<Vec3>{p, q, s, 0.5 * (p + q)}, r});
  expectRelative(sliver.volume, expected);
}

TEST(Volume, RegularTetrahedron) {
  const std::vector<Vec3> t = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const double edge = std::sqrt(8.0);
  const double dihedral = std::acos(1.0 / 3.0);
  const SschMeasures m = measure({t, 0.0});
  expectRelative(m.hull_volume, edge * edge * edge / (6 * std::sqrt(2.0)));
  expectRelative(m.hull_area, std::sqrt(3.0) * edge * edge);
  expectRelative(m.mean_curvature, 0.5 * 6 * edge * (kPi - dihedral));
}

TEST(Volume, ScaleInvariance) {
  std::vector<Vec3> box;
  for (int i = 0; i < 8; ++i) box.emplace_back(i & 1 ? 1 : 0, i & 2 ? 2 : 0, i & 4 ? 3 : 0);
  const double unit = measure({box, 0.5}).volume;
  for (double s : {1e-4, 1e3}) {
    std::vector<Vec3> scaled;
    for (const Vec3& p : box) scaled.push_back(s * p + Vec3(7 * s, -3 * s, s));
    expectRelative(measure({scaled, 0.5 * s}).volume, unit * s * s * s, 1e-12);
  }
}

TEST(Volume, MatchesMonteCarloWithinFourSigma) {
  test::Random random(99);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Vec3> points;
    const int n = random.integer(1, 7);
    for (int i = 0; i < n; ++i) points.push_back(random.inBox(0.5));
    if (trial % 4 == 1) {
      for (Vec3& p : points) p.z() = 0.1;  // flat
    }
    const double radius = random.uniform(0.05, 0.3);
    const double exact = measure({points, radius}).volume;
    // Sample the bounding box of the points grown by the radius.
    Vec3 lo = points[0], hi = points[0];
    for (const Vec3& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lo.array() -= radius;
    hi.array() += radius;
    const double box = (hi - lo).prod();
    const int samples = 40000;
    int inside = 0;
    for (int s = 0; s < samples; ++s) {
      const Vec3 x(random.uniform(lo.x(), hi.x()), random.uniform(lo.y(), hi.y()),
                   random.uniform(lo.z(), hi.z()));
      if (oracle::bruteForcePointHullDistance(points, x) <= radius) ++inside;
    }
    const double fraction = static_cast<double>(inside) / samples;
    const double estimate = fraction * box;
    const double sigma = box * std::sqrt(fraction * (1 - fraction) / samples);
    EXPECT_NEAR(exact, estimate, 4 * sigma) << "trial " << trial << " n " << n;
  }
}

// CGAL's hull lists its faces in an order that follows heap addresses; the measures must not
// depend on it (the fitter records them, and its output is bit-identical from run to run).
TEST(Volume, BitIdenticalWhateverTheHeapLooksLike) {
  test::Random random(2026);
  for (int trial = 0; trial < 20; ++trial) {
    // Points on the faces and edges of a box make coplanar facets, which CGAL triangulates
    // differently from run to run; random points in the box make a hull of triangles only.
    std::vector<Vec3> points;
    const int n = random.integer(8, 120);
    for (int i = 0; i < n; ++i) {
      Vec3 p = random.inBox(0.5);
      if (trial % 2 == 0) {
        p.x() = p.x() < 0 ? -0.5 : 0.5;
        if (i % 3 == 0) p.y() = p.y() < 0 ? -0.5 : 0.5;
      }
      points.push_back(p + Vec3(3, -2, 1));
    }
    const SschMeasures first = measure({points, 0.1});
    std::vector<std::unique_ptr<char[]>> clutter;
    for (int repeat = 0; repeat < 8; ++repeat) {
      // Leave holes of random sizes in the heap so the hull's nodes land elsewhere.
      for (int k = random.integer(1, 64); k > 0; --k) {
        clutter.push_back(std::make_unique<char[]>(random.integer(8, 600)));
      }
      for (std::size_t k = repeat % 3; k < clutter.size(); k += 3) clutter[k].reset();
      std::vector<Vec3> shuffled = points;
      std::reverse(shuffled.begin(), shuffled.end());
      const SschMeasures again = measure({shuffled, 0.1});
      EXPECT_EQ(again.hull_volume, first.hull_volume) << "trial " << trial;
      EXPECT_EQ(again.hull_area, first.hull_area) << "trial " << trial;
      EXPECT_EQ(again.mean_curvature, first.mean_curvature) << "trial " << trial;
    }
  }
}

// Points that are collinear or coplanar but for the rounding of their coordinates make solids a
// few ulps thick, whose facet normals are cross products of nearly parallel edges. The true
// volume lies between the SSCHs of the ideal segment or polygon with the radius shrunk and grown
// by the thickness w (each set lies within w of the other), both closed forms; w is ~1e-16 of
// the size, so the sandwich is tight.
TEST(Volume, NearlyDegenerateSolidsLieBetweenClosedForms) {
  test::Random random(4711);
  int solids = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double size = std::pow(10.0, random.uniform(-3, 3));
    const Vec3 origin = size * random.inBox(5.0);
    const double r = size * random.uniform(0.01, 0.3);
    std::vector<Vec3> points;
    double lower = 0.0;
    double upper = 0.0;
    double w = 0.0;  // the largest distance of a rounded point from the ideal set
    if (trial % 2 == 0) {
      // A needle: points on a segment of length `size` along a random direction.
      const Vec3 u = random.onSphere();
      for (int i = 0, n = random.integer(4, 9); i < n; ++i) {
        const double t = i < 2 ? i : random.unit();
        points.push_back(origin + t * size * u);
        w = std::max(w, (points.back() - origin).cross(u).norm());
      }
      const auto capsule = [&](double radius) {
        return kPi * radius * radius * size + 4.0 / 3.0 * kPi * radius * radius * radius;
      };
      lower = capsule(r - w);
      upper = capsule(r + w);
    } else {
      // A slab: a regular polygon of `size` in a random plane.
      const Vec3 u = random.onSphere();
      const Vec3 v = u.unitOrthogonal();
      const int n = random.integer(3, 9);
      const double phase = random.uniform(0, 2 * kPi);
      for (int i = 0; i < n; ++i) {
        const double a = phase + 2 * kPi * i / n;
        const Vec3 ideal = size * (std::cos(a) * u + std::sin(a) * v);
        points.push_back(origin + ideal);
        w = std::max(w, std::abs((points.back() - origin).dot(u.cross(v))));
      }
      const double area = 0.5 * n * size * size * std::sin(2 * kPi / n);
      const double perimeter = 2 * n * size * std::sin(kPi / n);
      const auto slab = [&](double radius) {
        return 2 * area * radius + 0.5 * kPi * perimeter * radius * radius +
               4.0 / 3.0 * kPi * radius * radius * radius;
      };
      lower = slab(r - w);
      upper = slab(r + w);
    }
    const SschMeasures m = measure({points, r});
    if (m.dimension == 3) ++solids;
    // 1e-12 relative covers the double evaluation of the closed forms and of u, v.
    EXPECT_GE(m.volume, lower * (1 - 1e-12)) << "trial " << trial << " dimension " << m.dimension;
    EXPECT_LE(m.volume, upper * (1 + 1e-12)) << "trial " << trial << " dimension " << m.dimension;
  }
  EXPECT_GT(solids, 100);  // rounding makes most of them solids, which is the case under test
}

}  // namespace
}  // namespace ssch
