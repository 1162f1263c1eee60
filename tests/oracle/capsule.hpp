// Capsules (the SSCHs with n = 2) enclosing a point set, for the fitter's tests and benchmark,
// independent of the fitter's code: closed-form point-segment distances, no GJK, no SLP.
//
//   pcaCapsule      the axis through the centroid along the principal axis of the points; the
//                   radius is the largest distance from that line, the segment the shortest one
//                   on it that covers every point with that radius.
//   optimalCapsule  minimises pi r^2 L + 4/3 pi r^3 over segments [a, b] and r, subject to
//                   |x_j - c_j(a, b)|^2 <= r^2 for every point (c_j the closest point of the
//                   segment), with NLopt's SLSQP from several starts (the PCA capsule, the
//                   minimum sphere's neighbourhood along each principal axis, and seeded random
//                   pairs of points). Each result's radius is then recomputed as the largest
//                   distance, so every returned capsule contains the points (in double rounding)
//                   whatever the optimiser's tolerance.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ssch::oracle {

struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double volume() const;
};

/// The largest distance of `points` from the segment [a, b].
double largestSegmentDistance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b);

Capsule pcaCapsule(const std::vector<Eigen::Vector3d>& points);

/// `random_starts` seeded random pairs besides the structured starts.
Capsule optimalCapsule(const std::vector<Eigen::Vector3d>& points, int random_starts = 8,
                       std::uint64_t seed = 1);

}  // namespace ssch::oracle
