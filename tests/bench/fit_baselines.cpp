#include "bench/fit_baselines.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Min_sphere_of_spheres_d.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/optimal_bounding_box.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace ssch::bench {
namespace {

using Q = CGAL::Gmpq;
using QVec = std::array<Q, 3>;

QVec exact(const Vec3& v) {
  return {Q(v.x()), Q(v.y()), Q(v.z())};
}

Q dot(const QVec& a, const QVec& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

QVec minus(const QVec& a, const QVec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

/// Exact |x - c|^2.
Q squaredDistance(const Vec3& x, const Vec3& c) {
  const QVec d = minus(exact(x), exact(c));
  return dot(d, d);
}

/// Exact squared distance of x from the segment [a, b] (closest parameter clamped to [0, 1]).
Q squaredSegmentDistance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const QVec qa = exact(a);
  const QVec d = minus(exact(b), qa);
  const QVec xa = minus(exact(x), qa);
  const Q dd = dot(d, d);
  if (dd == 0) return dot(xa, xa);
  Q t = dot(xa, d) / dd;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  const QVec e{xa[0] - t * d[0], xa[1] - t * d[1], xa[2] - t * d[2]};
  return dot(e, e);
}

/// The smallest double whose square is >= `squared` (>= 0).
double smallestRadius(const Q& squared) {
  double r = std::sqrt(CGAL::to_double(squared));
  while (Q(r) * Q(r) < squared) r = std::nextafter(r, std::numeric_limits<double>::infinity());
  while (r > 0.0) {
    const double lower = std::nextafter(r, 0.0);
    if (Q(lower) * Q(lower) < squared) break;
    r = lower;
  }
  return r;
}

/// The smallest double >= `value` (>= 0).
double smallestAbove(const Q& value) {
  double h = CGAL::to_double(value);
  while (Q(h) < value) h = std::nextafter(h, std::numeric_limits<double>::infinity());
  while (h > 0.0 && Q(std::nextafter(h, 0.0)) >= value) h = std::nextafter(h, 0.0);
  return h;
}

/// Sets `radius` to the smallest double that contains every point exactly (`squared` gives a
/// point's exact squared distance), after counting the points outside it as given.
template <typename SquaredDistance>
Containment tightRadius(double& radius, const std::vector<Vec3>& points,
                        const SquaredDistance& squared) {
  Containment c;
  c.checked = points.size();
  const Q r2 = Q(radius) * Q(radius);
  Q worst = 0;
  for (const Vec3& p : points) {
    const Q d2 = squared(p);
    if (d2 > r2) ++c.violations;
    if (d2 > worst) worst = d2;
  }
  const double tight = smallestRadius(worst);
  c.max_excess = std::max(0.0, tight - radius);
  radius = tight;
  return c;
}

/// Exact |axes.row(i) . (x - center)|.
Q exactOffset(const OrientedBox& box, int i, const Vec3& x) {
  const QVec d = minus(exact(x), exact(box.center));
  const Q s = dot(exact(box.axes.row(i).transpose()), d);
  return s < 0 ? Q(-s) : s;
}

}  // namespace

double Sphere::volume() const {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

double OrientedBox::volume() const {
  return 8.0 * half.x() * half.y() * half.z() / std::abs(axes.determinant());
}

bool containsExactly(const Sphere& sphere, const Vec3& x) {
  return squaredDistance(x, sphere.center) <= Q(sphere.radius) * Q(sphere.radius);
}

bool containsExactly(const OrientedBox& box, const Vec3& x) {
  for (int i = 0; i < 3; ++i) {
    if (exactOffset(box, i, x) > Q(box.half[i])) return false;
  }
  return true;
}

bool containsExactly(const oracle::Capsule& capsule, const Vec3& x) {
  return squaredSegmentDistance(x, capsule.a, capsule.b) <= Q(capsule.radius) * Q(capsule.radius);
}

Contained<Sphere> minimumSphere(const std::vector<Vec3>& points) {
  if (points.empty()) throw std::invalid_argument("minimumSphere: no points");
  using K = CGAL::Simple_cartesian<double>;
  using Traits = CGAL::Min_sphere_of_spheres_d_traits_3<K, double>;
  std::vector<Traits::Sphere> spheres;
  for (const Vec3& p : points) spheres.emplace_back(K::Point_3(p.x(), p.y(), p.z()), 0.0);
  CGAL::Min_sphere_of_spheres_d<Traits> ms(spheres.begin(), spheres.end());
  Contained<Sphere> out;
  auto c = ms.center_cartesian_begin();
  for (int i = 0; i < 3; ++i, ++c) out.shape.center[i] = *c;
  out.shape.radius = ms.radius();
  out.containment = tightRadius(out.shape.radius, points, [&](const Vec3& p) {
    return squaredDistance(p, out.shape.center);
  });
  return out;
}

Contained<OrientedBox> optimalBox(const std::vector<Vec3>& points, std::uint32_t seed) {
  if (points.size() < 4) throw std::invalid_argument("optimalBox: needs at least 4 points");
  // Exact predicates: CGAL's internal convex hull of the points crashes with inexact ones on
  // coplanar input (tessellated cylinders).
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> in;
  for (const Vec3& p : points) in.emplace_back(p.x(), p.y(), p.z());
  K::Aff_transformation_3 rotation;
  CGAL::oriented_bounding_box(in, rotation, CGAL::parameters::random_seed(seed));
  Contained<OrientedBox> out;
  OrientedBox& box = out.shape;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) box.axes(i, j) = rotation.m(i, j);
  }
  // The box CGAL means: the extents of the rotated points along each row, in doubles.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (const Vec3& p : points) {
    const Vec3 y = box.axes * p;
    lo = lo.cwiseMin(y);
    hi = hi.cwiseMax(y);
  }
  box.center = box.axes.inverse() * (0.5 * (lo + hi));
  box.half = 0.5 * (hi - lo);
  // Exactly about that centre: count the points outside, then make each half extent the
  // smallest double that contains them all.
  Containment& c = out.containment;
  c.checked = points.size();
  std::array<Q, 3> worst{0, 0, 0};
  for (const Vec3& p : points) {
    bool outside = false;
    for (int i = 0; i < 3; ++i) {
      const Q s = exactOffset(box, i, p);
      if (s > Q(box.half[i])) outside = true;
      if (s > worst[i]) worst[i] = s;
    }
    if (outside) ++c.violations;
  }
  for (int i = 0; i < 3; ++i) {
    const double tight = smallestAbove(worst[i]);
    c.max_excess = std::max(c.max_excess, tight - box.half[i]);
    box.half[i] = tight;
  }
  return out;
}

Contained<oracle::Capsule> containingCapsule(const oracle::Capsule& capsule,
                                             const std::vector<Vec3>& points) {
  Contained<oracle::Capsule> out{capsule, {}};
  out.containment = tightRadius(out.shape.radius, points, [&](const Vec3& p) {
    return squaredSegmentDistance(p, out.shape.a, out.shape.b);
  });
  return out;
}

}  // namespace ssch::bench
