#include "ssch/fit/primitive_mesh.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace ssch::fit {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;

/// Finest sphere subdivision (10 * 4^6 + 2 = 40,962 vertices, relative excess ~6e-5).
constexpr int kMaxSphereLevel = 6;
/// Most cylinder sides (relative excess ~3e-8).
constexpr int kMaxCylinderSides = 8192;

void checkTolerance(double tolerance) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    throw std::invalid_argument("primitive tessellation: tolerance must be positive");
  }
}

/// The unit icosahedron subdivided `level` times (edge midpoints pushed onto the sphere).
std::vector<Vec3> unitIcosphere(int level) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (Vec3& p : v) p.normalize();
  std::vector<std::array<int, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      if (auto it = midpoint.find(key); it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> finer;
    finer.reserve(4 * faces.size());
    for (const auto& [a, b, c] : faces) {
      const int ab = mid(a, b);
      const int bc = mid(b, c);
      const int ca = mid(c, a);
      finer.push_back({a, ab, ca});
      finer.push_back({b, bc, ab});
      finer.push_back({c, ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  return v;
}

/// The smallest distance of the origin from a face plane of conv(points) (the hull's inradius
/// about the origin), from CGAL's hull with exact predicates and planes evaluated in double.
double hullInradius(const std::vector<Vec3>& points) {
  std::vector<Point3> cgal;
  cgal.reserve(points.size());
  for (const Vec3& p : points) cgal.emplace_back(p.x(), p.y(), p.z());
  CGAL::Surface_mesh<Point3> hull;
  CGAL::convex_hull_3(cgal.begin(), cgal.end(), hull);
  double inradius = std::numeric_limits<double>::infinity();
  for (const auto face : hull.faces()) {
    std::array<Vec3, 3> corner = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    int k = 0;
    for (const auto vertex : hull.vertices_around_face(hull.halfedge(face))) {
      if (k == 3) break;
      const Point3& p = hull.point(vertex);
      corner[k++] = Vec3(p.x(), p.y(), p.z());
    }
    const Vec3 normal = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
    inradius = std::min(inradius, std::abs(normal.dot(corner[0])) / normal.norm());
  }
  return inradius;
}

}  // namespace

std::vector<Vec3> boxVertices(const Vec3& size) {
  const Vec3 half = size / 2.0;  // exact: a division by two
  std::vector<Vec3> out;
  for (int k = 0; k < 8; ++k) {
    out.emplace_back((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                     (k & 4) ? half.z() : -half.z());
  }
  return out;
}

std::vector<Vec3> cylinderVertices(double radius, double length, double tolerance) {
  checkTolerance(tolerance);
  int sides = 8;
  while (sides < kMaxCylinderSides && 1.0 / std::cos(std::numbers::pi / sides) - 1.0 > tolerance) {
    ++sides;
  }
  // Each side of the N-gon of circumradius R / cos(pi / N) is at distance R from the axis.
  const double circumradius =
      radius / std::cos(std::numbers::pi / sides) * (1.0 + kPrimitiveMargin);
  const double half = length / 2.0;
  std::vector<Vec3> out;
  out.reserve(2 * static_cast<std::size_t>(sides));
  for (const double z : {-half, half}) {
    for (int k = 0; k < sides; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / sides;
      out.emplace_back(circumradius * std::cos(angle), circumradius * std::sin(angle), z);
    }
  }
  return out;
}

std::vector<Vec3> sphereVertices(double radius, double tolerance) {
  checkTolerance(tolerance);
  std::vector<Vec3> unit;
  double inradius = 0.0;
  for (int level = 0; level <= kMaxSphereLevel; ++level) {
    unit = unitIcosphere(level);
    inradius = hullInradius(unit);
    if (1.0 / inradius - 1.0 <= tolerance) break;
  }
  // conv(unit) contains the ball of radius `inradius`; scaled by radius / inradius it contains
  // the ball of `radius`.
  const double scale = radius / inradius * (1.0 + kPrimitiveMargin);
  for (Vec3& p : unit) p *= scale;
  return unit;
}

}  // namespace ssch::fit
