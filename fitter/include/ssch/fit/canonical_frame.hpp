// A frame of a body defined by its geometry alone (issue 4: a fit must not depend on how the mesh
// happens to be oriented). The fitter solves eq. 33/34 in this frame and maps the result back:
// V(r; P) is equivariant under every isometry x -> R x + t (R orthogonal, reflections included),
// so a fit found in the canonical frame is a fit of the same volume in the original one. A body
// and any rigidly moved or mirrored copy of it have the same canonical coordinates up to
// rounding, and bit-identical ones after the snap of canonicalPoints, so every frame-dependent
// step of the search (the random picks, which index the targets; the box starts; the SLP's
// axis-aligned step box and coordinate-wise difference quotients) sees the same problem.
//
// The frame: origin at the centroid of the points; axes the principal axes of their covariance,
// longest first, each signed so that the third moment along it is >= 0. Eigenvalues closer than
// kDegenerateGap x the largest leave their eigenvectors undetermined (the solver returns whatever
// rounding makes of them); there, geometric rules decide (see canonicalFrame). On a symmetric body
// the sign or in-plane choice is decided by rounding, but then either choice gives the same point
// set up to rounding, which is all the fit needs.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch::fit {

struct CanonicalFrame {
  Vec3 origin = Vec3::Zero();
  /// Rows: orthonormal axes (determinant +1 or -1: mirror images share their canonical frame).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();

  Vec3 toFrame(const Vec3& p) const { return axes * (p - origin); }
  Vec3 fromFrame(const Vec3& q) const { return axes.transpose() * q + origin; }
};

/// Relative eigenvalue gap below which two principal axes count as equal. The eigenvectors of a
/// symmetric 3x3 matrix computed in doubles are off by about 1e-16 x lambda_max / gap (rad);
/// above this gap that is <= 1e-10, far below the fit's own tolerance.
inline constexpr double kDegenerateGap = 1e-6;

/// The canonical frame of `points` (at least one). Degenerate cases:
///  - two equal eigenvalues: the distinct axis a (signed by its third moment) comes first; the
///    second axis points from the centroid to the point farthest from the line along a (near
///    ties, within 1e-9 relative: the one farthest along a, then the first); the third is
///    a x u, signed by its third moment;
///  - three equal eigenvalues (a cube, a regular polyhedron): a points to the point farthest
///    from the centroid (near ties: the first), then as above;
///  - all points on the line along a: any axes perpendicular to it (the body is symmetric about
///    it).
CanonicalFrame canonicalFrame(std::span<const Vec3> points);

/// Canonical coordinates are snapped to a grid of 2^-kSnapBits of the largest one's binade
/// (quantum about 1e-9 to 2e-9 of the body's size).
inline constexpr int kSnapBits = 30;

/// `points` in `frame`, snapped to the grid of kSnapBits, without duplicates, sorted
/// lexicographically. Why snap: the fit's search (random picks, SLP, line search, CGAL's OBB) is
/// deterministic but not continuous in its input: the SLP often stops at its iteration cap, and
/// from coordinates that differ in the last bit it ends up to 1e-3 apart (measured: panda's
/// finger at n = 8). Copies of a body in other orientations have canonical coordinates that
/// differ by rounding, about 1e-15 of the size; snapped, they are bit-identical, so the search is
/// too, unless a coordinate lies within that rounding of a grid boundary (about one in 1e6
/// coordinates). The snapped points move by at most half a quantum (about 1e-9 of the size);
/// the fitter validates the result on the original vertices and raises r by that much at most.
std::vector<Vec3> canonicalPoints(const CanonicalFrame& frame, std::span<const Vec3> points);

}  // namespace ssch::fit
