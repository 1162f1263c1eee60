// The URDF primitives' point sets contain the primitives, proven with CGAL's exact kernel: for
// every facet of the exact convex hull of the double vertices, the primitive's support value in
// the facet normal's direction is at most the plane's offset (squared comparisons, no sqrt), and
// they stick out by no more than the tolerance.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <vector>

#include "ssch/fit/primitive_mesh.hpp"

namespace ssch::fit {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using Point = Kernel::Point_3;
using Plane = Kernel::Plane_3;

/// Exact facet planes of conv(points), oriented with the origin on the negative side.
std::vector<Plane> hullPlanes(const std::vector<Vec3>& points) {
  std::vector<Point> exact;
  for (const Vec3& p : points) exact.emplace_back(p.x(), p.y(), p.z());
  CGAL::Surface_mesh<Point> hull;
  CGAL::convex_hull_3(exact.begin(), exact.end(), hull);
  std::vector<Plane> planes;
  for (const auto face : hull.faces()) {
    std::vector<Point> corner;
    for (const auto v : hull.vertices_around_face(hull.halfedge(face)))
      corner.push_back(hull.point(v));
    Plane plane(corner[0], corner[1], corner[2]);
    if (plane.oriented_side(Point(0, 0, 0)) == CGAL::ON_POSITIVE_SIDE) plane = plane.opposite();
    planes.push_back(plane);
  }
  return planes;
}

/// The ball of `radius` about the origin lies in every half-space a x + b y + c z + d <= 0.
bool containsBall(const std::vector<Plane>& planes, double radius) {
  const FT r(radius);
  return std::all_of(planes.begin(), planes.end(), [&](const Plane& p) {
    const FT n2 = p.a() * p.a() + p.b() * p.b() + p.c() * p.c();
    return p.d() <= 0 && p.d() * p.d() >= r * r * n2;
  });
}

/// The cylinder of `radius` and `length` along z about the origin: support R |n_xy| + L/2 |n_z|.
bool containsCylinder(const std::vector<Plane>& planes, double radius, double length) {
  const FT r(radius);
  const FT half = FT(length) / 2;
  return std::all_of(planes.begin(), planes.end(), [&](const Plane& p) {
    const FT slack = -p.d() - CGAL::abs(p.c()) * half;  // must exceed R |n_xy|
    return slack >= 0 && slack * slack >= r * r * (p.a() * p.a() + p.b() * p.b());
  });
}

double maxNorm(const std::vector<Vec3>& points, bool radial) {
  double out = 0.0;
  for (const Vec3& p : points) out = std::max(out, radial ? p.head<2>().norm() : p.norm());
  return out;
}

TEST(FitPrimitive, BoxIsItsCorners) {
  const std::vector<Vec3> corners = boxVertices(Vec3(0.1, 0.3, 0.7));
  ASSERT_EQ(corners.size(), 8u);
  for (const Vec3& c : corners) {
    EXPECT_EQ(std::abs(c.x()), 0.05);
    EXPECT_EQ(std::abs(c.y()), 0.15);
    EXPECT_EQ(std::abs(c.z()), 0.35);
  }
}

TEST(FitPrimitive, CylinderPrismContainsTheCylinderExactly) {
  for (const double tolerance : {1e-1, 1e-2, kPrimitiveTolerance, 1e-4}) {
    for (const auto& [radius, length] : {std::pair{0.05, 0.2}, {0.085, 0.01}, {1.3, 7.0}}) {
      const std::vector<Vec3> points = cylinderVertices(radius, length, tolerance);
      EXPECT_TRUE(containsCylinder(hullPlanes(points), radius, length))
          << radius << " " << length << " " << tolerance;
      EXPECT_LE(maxNorm(points, true), radius * (1.0 + tolerance) * (1.0 + 1e-9));
      for (const Vec3& p : points) EXPECT_EQ(std::abs(p.z()), length / 2);
    }
  }
  // Without the circumscription (vertices on the cylinder) the check fails: the oracle bites.
  std::vector<Vec3> inscribed = cylinderVertices(0.05, 0.2, 1e-2);
  const double shrink = 0.05 / maxNorm(inscribed, true);
  for (Vec3& p : inscribed) p.head<2>() *= shrink;
  EXPECT_FALSE(containsCylinder(hullPlanes(inscribed), 0.05, 0.2));
}

TEST(FitPrimitive, SpherePolyhedronContainsTheBallExactly) {
  for (const double tolerance : {1e-1, 1e-2, kPrimitiveTolerance}) {
    for (const double radius : {0.001, 0.1, 2.5}) {
      const std::vector<Vec3> points = sphereVertices(radius, tolerance);
      EXPECT_TRUE(containsBall(hullPlanes(points), radius)) << radius << " " << tolerance;
      EXPECT_LE(maxNorm(points, false), radius * (1.0 + tolerance) * (1.0 + 1e-9));
      EXPECT_GE(points.size(), 12u);
    }
  }
  std::vector<Vec3> inscribed = sphereVertices(1.0, 1e-2);
  for (Vec3& p : inscribed) p.normalize();
  EXPECT_FALSE(containsBall(hullPlanes(inscribed), 1.0));
}

TEST(FitPrimitive, DefaultTessellationSizes) {
  // Documented in the README: 50 prism sides and 2,562 sphere vertices at 0.2 %.
  EXPECT_EQ(cylinderVertices(1.0, 1.0).size(), 100u);
  EXPECT_EQ(sphereVertices(1.0).size(), 2562u);
}

}  // namespace
}  // namespace ssch::fit
