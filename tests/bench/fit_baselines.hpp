// The bounding volumes the fitter benchmark compares the fitted SSCHs with (issue 4, Sec. 6), each
// made to contain the points provably, and its volume in closed form:
//   minimum sphere    CGAL's Min_sphere_of_spheres_d (points as spheres of radius 0), 4/3 pi r^3;
//   optimal box       CGAL::oriented_bounding_box (Optimal_bounding_box package), the product of
//                     its extents;
//   capsules          oracle/capsule.hpp (PCA and optimal), pi r^2 L + 4/3 pi r^3.
// CGAL computes in doubles, so a vertex may lie outside its result by a rounding error. Each
// baseline is therefore checked against every given point in exact rational arithmetic
// (CGAL::Gmpq), the number of points outside is recorded, and its size (radius, half extents) is
// then set to the smallest double for which every point is inside exactly (raised where points
// were outside, tightened by rounding errors otherwise). Convex baselines that
// contain the corners of a body's convex hull contain the whole body.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "oracle/capsule.hpp"

namespace ssch::bench {

using Vec3 = Eigen::Vector3d;

/// What the exact containment check found before the size was raised.
struct Containment {
  std::size_t checked = 0;     ///< points checked
  std::size_t violations = 0;  ///< points outside the baseline as computed
  double max_excess = 0.0;     ///< by how much the size was raised (largest over radius/extents)
};

struct Sphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
  double volume() const;
};

/// The box {x : |axes.row(i) . (x - center)| <= half[i]}; axes' rows are unit vectors up to
/// rounding, so the volume is prod(2 half) / |det(axes)|.
struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Vec3 half = Vec3::Zero();
  double volume() const;
};

template <typename Shape>
struct Contained {
  Shape shape;
  Containment containment;
};

/// CGAL's minimum enclosing sphere of `points` (non-empty), with the smallest radius that
/// contains them exactly about CGAL's centre.
Contained<Sphere> minimumSphere(const std::vector<Vec3>& points);

/// CGAL's optimal oriented bounding box of `points` (at least 4 affinely spanning R^3): CGAL's
/// rotation, centred on the points' extents along its rows, with the smallest half extents that
/// contain them exactly.
/// CGAL's search is randomised: `seed` makes it deterministic.
Contained<OrientedBox> optimalBox(const std::vector<Vec3>& points, std::uint32_t seed = 1);

/// `capsule` with the smallest radius that contains `points` exactly (the segment is kept).
Contained<oracle::Capsule> containingCapsule(const oracle::Capsule& capsule,
                                             const std::vector<Vec3>& points);

/// Exactly whether x lies in each shape (for the test).
bool containsExactly(const Sphere& sphere, const Vec3& x);
bool containsExactly(const OrientedBox& box, const Vec3& x);
bool containsExactly(const oracle::Capsule& capsule, const Vec3& x);

}  // namespace ssch::bench
