#include "oracle/brute_force_distance.hpp"

#include <algorithm>
#include <limits>

namespace ssch::oracle {

using Vec = Eigen::Vector3d;

double pointSegmentDistance(const Vec& x, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}

double pointTriangleDistance(const Vec& x, const Vec& a, const Vec& b, const Vec& c) {
  const Vec n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  const double edges = std::min({pointSegmentDistance(x, a, b), pointSegmentDistance(x, b, c),
                                 pointSegmentDistance(x, c, a)});
  if (nn == 0.0) return edges;
  // Inside the prism over the triangle iff x projects to the same side of all three edges.
  const Vec p = x - n * (n.dot(x - a) / nn);
  const bool inside = n.dot((b - a).cross(p - a)) >= 0.0 && n.dot((c - b).cross(p - b)) >= 0.0 &&
                      n.dot((a - c).cross(p - c)) >= 0.0;
  return inside ? std::min(edges, (x - p).norm()) : edges;
}

namespace {

bool insideTetrahedron(const Vec& x, const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const double volume = (b - a).dot((c - a).cross(d - a));
  if (volume == 0.0) return false;
  const auto same = [&](const Vec& p, const Vec& q, const Vec& r, const Vec& s) {
    return (q - p).dot((r - p).cross(s - p)) * volume >= 0.0;
  };
  return same(x, b, c, d) && same(a, x, c, d) && same(a, b, x, d) && same(a, b, c, x);
}

}  // namespace

double bruteForcePointHullDistance(const std::vector<Vec>& p, const Vec& x) {
  const std::size_t n = p.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    best = std::min(best, (x - p[i]).norm());
    for (std::size_t j = i + 1; j < n; ++j) {
      best = std::min(best, pointSegmentDistance(x, p[i], p[j]));
      for (std::size_t k = j + 1; k < n; ++k) {
        best = std::min(best, pointTriangleDistance(x, p[i], p[j], p[k]));
        for (std::size_t l = k + 1; l < n; ++l) {
          if (insideTetrahedron(x, p[i], p[j], p[k], p[l])) return 0.0;
        }
      }
    }
  }
  return best;
}

}  // namespace ssch::oracle
