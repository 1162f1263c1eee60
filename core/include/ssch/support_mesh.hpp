// Triangle meshes of SSCHs for viewing: the support-point mesh of paper eq. 32.
//
// For every unit vector n_s of a latitude/longitude grid the support point
//   x_s = r n_s + argmax_{p in P} p . n_s                                   (eq. 32)
// is a point of the SSCH's surface; connecting them as the grid is connected gives a polyhedron
// that approximates the SSCH from inside. It is for display and for the paper's volume estimate,
// not a conservative bound.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// Spherical grid: `latitudes` rings between the poles (>= 1) and `longitudes` meridians (>= 3).
struct SphereGrid {
  int latitudes = 24;
  int longitudes = 48;
};

/// The unit vectors of the grid: north pole, the rings from north to south, south pole.
std::vector<Vec3> sphereGridDirections(const SphereGrid& grid);

/// The support-point mesh of eq. 32. Throws std::invalid_argument for a grid out of range.
TriangleMesh supportMesh(const SschView& ssch, const SphereGrid& grid = {});

/// Volume enclosed by a closed, consistently oriented triangle mesh (divergence theorem).
double enclosedVolume(const TriangleMesh& mesh);

}  // namespace ssch
