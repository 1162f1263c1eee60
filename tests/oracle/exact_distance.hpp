// Independent oracles for tests: exact distances computed with CGAL's exact arithmetic.
// Nothing here uses ssch's own geometry code.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <vector>

namespace ssch::oracle {

/// Exact Euclidean distance between conv(a) and conv(b) for double input points: solved in
/// doubles, finished and certified in exact arithmetic (CGAL::Gmpzf; CGAL's exact QP solver as a
/// fallback; see exact_distance.cpp), then rounded to the nearest double (correctly rounded:
/// |error| <= 0.5 ulp of the true value). Both sets must be non-empty; throws
/// std::invalid_argument on empty sets or non-finite coordinates.
double exactHullDistance(const std::vector<Eigen::Vector3d>& a,
                         const std::vector<Eigen::Vector3d>& b);

/// Exact distance from point x to conv(points), as above.
double exactPointHullDistance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& x);

struct ExactSquaredDistance;  // opaque: the exact rational d^2

/// The exact distance d between two hulls, bracketed by doubles, with the realizing points.
struct HullDistance {
  double nearest = 0.0;  ///< d rounded to the nearest double (what exactHullDistance returns)
  double down = 0.0;     ///< the largest double <= d (so x <= d iff x <= down, for a double x)
  double up = 0.0;       ///< the smallest double >= d (equal to down when d is a double)
  /// Exact realizing points p in conv(a), q in conv(b) with |p - q| = d, each coordinate rounded
  /// to a double (within a few ulp; not exact).
  Eigen::Vector3d closest_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d closest_b = Eigen::Vector3d::Zero();
  /// The exact d^2 (set by exactHullDistanceDetail).
  std::shared_ptr<const ExactSquaredDistance> exact;

  /// Sign (-1, 0 or 1) of (t1 + t2 + ...) - d, decided exactly for finite double terms: e.g.
  /// compareSum({lower, ra, rb}) <= 0 iff lower <= d - ra - rb holds for the exact d.
  int compareSum(std::initializer_list<double> terms) const;
};

/// As exactHullDistance, with the bracket and realizing points.
HullDistance exactHullDistanceDetail(const std::vector<Eigen::Vector3d>& a,
                                     const std::vector<Eigen::Vector3d>& b);

}  // namespace ssch::oracle
