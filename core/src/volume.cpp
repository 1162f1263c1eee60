// Steiner's formula on the exact convex hull. See volume.hpp.
#include "ssch/volume.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "ssch/convex_hull.hpp"

namespace ssch {
namespace {

// An unevaluated sum hi + lo, for the accurate cross product below.
struct TwoDouble {
  double hi;
  double lo;
};

// a + b exactly (Knuth's TwoSum).
TwoDouble exactSum(double a, double b) {
  const double sum = a + b;
  const double b_part = sum - a;
  return {sum, (a - (sum - b_part)) + (b - b_part)};
}

// x y to about 2^-106 |x| |y|: the leading product is exact with fma, the cross terms are small.
TwoDouble product(TwoDouble x, TwoDouble y) {
  const double leading = x.hi * y.hi;
  return {leading, std::fma(x.hi, y.hi, -leading) + (x.hi * y.lo + x.lo * y.hi)};
}

double difference(TwoDouble x, TwoDouble y) {
  const TwoDouble leading = exactSum(x.hi, -y.hi);
  return leading.hi + (leading.lo + (x.lo - y.lo));
}

// (b - a) x (c - a) with a relative error of a few ulps. On a solid that is flat or thin only by
// the rounding of its coordinates, the edges of its small facets are parallel to within 1e-16,
// and a cross product in doubles is then mostly rounding error: the dihedral angles, and with
// them M, came out 10% and more too large on needles a few ulps thick (volume_test). Here the
// edges are exact pairs and the products exact to 2^-106 |b - a| |c - a|, far below what is
// left after the cancellation.
Vec3 accurateCross(const Vec3& a, const Vec3& b, const Vec3& c) {
  TwoDouble u[3];
  TwoDouble v[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = exactSum(b[k], -a[k]);
    v[k] = exactSum(c[k], -a[k]);
  }
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3;
    const int j = (k + 2) % 3;
    out[k] = difference(product(u[i], v[j]), product(u[j], v[i]));
  }
  return out;
}

// V, S, M of conv P; see volume.hpp for the lower-dimensional conventions.
struct HullMeasures {
  double volume = 0.0;
  double area = 0.0;
  double mean_curvature = 0.0;
};

HullMeasures polygonMeasures(const ConvexHull& hull) {
  Vec3 twice_area = Vec3::Zero();
  double perimeter = 0.0;
  const std::vector<int>& order = hull.polygon;
  // Relative coordinates keep the cross products accurate.
  const Vec3 origin = hull.corners[order[0]];
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Vec3& a = hull.corners[order[i]];
    const Vec3& b = hull.corners[order[(i + 1) % order.size()]];
    twice_area += (a - origin).cross(b - origin);
    perimeter += (b - a).norm();
  }
  HullMeasures m;
  m.area = twice_area.norm();  // both sides: 2 x (|twice_area| / 2)
  m.mean_curvature = 0.5 * std::numbers::pi * perimeter;
  return m;
}

// Every sum runs in the hull's canonical order (convex_hull.hpp), so the result is reproducible.
HullMeasures solidMeasures(const ConvexHull& hull) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : hull.corners) centre += v;
  centre /= static_cast<double>(hull.corners.size());

  HullMeasures m;
  // Twice the vector area of each facet, by a fan from its first corner; one normal per facet
  // for all its edges. The fan's triangles all face the same way, so their sum does not cancel.
  std::vector<Vec3> normal(hull.facets.size(), Vec3::Zero());
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const std::vector<int>& c = hull.facets[f].corners;
    const Vec3& first = hull.corners[c[0]];
    for (std::size_t i = 1; i + 1 < c.size(); ++i) {
      normal[f] += accurateCross(first, hull.corners[c[i]], hull.corners[c[i + 1]]);
    }
    // Relative to the centre, the volume's cone heights are accurate.
    const Vec3 p0 = first - centre;
    m.area += 0.5 * normal[f].norm();
    m.volume += p0.dot(normal[f]) / 6.0;
  }
  // M = 1/2 sum over polytope edges of length x exterior dihedral angle; each edge once, from the
  // facet that lists it from its smaller end.
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const HullFacet& facet = hull.facets[f];
    const std::size_t n = facet.corners.size();
    for (std::size_t i = 0; i < n; ++i) {
      const int a = facet.corners[i];
      const int b = facet.corners[(i + 1) % n];
      if (a > b) continue;
      const Vec3& n1 = normal[f];
      const Vec3& n2 = normal[facet.neighbour[i]];
      const double angle = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
      m.mean_curvature += 0.5 * (hull.corners[b] - hull.corners[a]).norm() * angle;
    }
  }
  return m;
}

HullMeasures hullMeasures(const ConvexHull& hull) {
  switch (hull.dimension) {
    case 1:
      return {0.0, 0.0, std::numbers::pi * (hull.corners[1] - hull.corners[0]).norm()};
    case 2:
      return polygonMeasures(hull);
    case 3:
      return solidMeasures(hull);
    default:
      return {};
  }
}

}  // namespace

double steinerVolume(const SschMeasures& hull, double r) {
  return hull.hull_volume +
         r * (hull.hull_area + r * (hull.mean_curvature + r * (4.0 / 3.0) * std::numbers::pi));
}

SschMeasures measure(const SschView& ssch) {
  const ConvexHull convex = convexHull(ssch.points);
  const HullMeasures hull = hullMeasures(convex);
  const double r = ssch.radius;
  SschMeasures m;
  m.dimension = convex.dimension;
  m.hull_volume = hull.volume;
  m.hull_area = hull.area;
  m.mean_curvature = hull.mean_curvature;
  m.volume = steinerVolume(m, r);
  m.area = hull.area + r * (2.0 * hull.mean_curvature + r * 4.0 * std::numbers::pi);
  return m;
}

}  // namespace ssch
