// Brute-force distance from a point to the convex hull of a few points, for tests. Independent of
// ssch's GJK: conv P is the union of the simplices of its points, so the distance is the minimum of
// the distances to every vertex, edge, triangle and tetrahedron of P (textbook closest-point
// regions, Ericson, "Real-Time Collision Detection", 5.1). Cost O(n^4): for n <= 10.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace ssch::oracle {

/// Distance from x to the segment [a, b].
double pointSegmentDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b);

/// Distance from x to the triangle (a, b, c); degenerate triangles fall back to their edges.
double pointTriangleDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Distance from x to conv(points) by enumeration of all sub-simplices.
double bruteForcePointHullDistance(const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& x);

}  // namespace ssch::oracle
