// Inputs for the GJK benchmarks: convex hulls (CGAL) of random point sets and of a robot's
// collision meshes. Nothing here uses ssch's geometry code, so the inputs are the same for every
// solver the benchmarks compare.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fcl/geometry/shape/convex.h"

namespace ssch::bench {

/// A convex polytope: its vertices (every point is a vertex of the hull) and its triangles,
/// counter-clockwise seen from outside, as indices into `vertices`.
struct HullMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// Convex hull of `points` (CGAL::convex_hull_3 into a Surface_mesh). Throws std::runtime_error
/// when the points do not span a volume.
HullMesh convexHull(const std::vector<Eigen::Vector3d>& points);

/// The hull as FCL's convex shape (faces as FCL's counted index lists, local AABB computed), the
/// form both benchmarks hand to fcl::distance.
std::shared_ptr<const fcl::Convexd> fclConvex(const HullMesh& hull);

/// A separated pair of hulls with `count` vertices each: points on the surfaces of two random
/// ellipsoids (semi-axes in [0.5, 1], random orientation), so every point is a hull vertex. B is
/// shifted along a random unit direction u until the support planes of A and B normal to u are
/// `gap` apart, so the hulls are at distance >= gap (and close to it).
struct HullPair {
  HullMesh a;
  HullMesh b;
};
HullPair randomSeparatedPair(int count, double gap, std::uint64_t seed);

/// One collision body of a robot, placed at the zero configuration.
struct RobotBody {
  std::string link;
  HullMesh hull;  ///< hull of the mesh vertices, in the robot's root frame
};

/// Reads `urdf` with a minimal string scan (<link>/<collision>/<origin>/<mesh filename>, <joint>
/// with <origin>/<parent>/<child>), places every link at the zero configuration (all joint values
/// 0: link pose = product of the joint origins from the root), loads the "v x y z" lines of each
/// collision mesh (Wavefront OBJ, path relative to the URDF's directory) and returns the hull of
/// each collision element. Throws std::runtime_error on anything it cannot read.
std::vector<RobotBody> loadRobotAtZero(const std::filesystem::path& urdf);

}  // namespace ssch::bench
