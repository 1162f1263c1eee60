#include "ssch/support_mesh.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ssch {

std::vector<Vec3> sphereGridDirections(const SphereGrid& grid) {
  if (grid.latitudes < 1 || grid.longitudes < 3) {
    throw std::invalid_argument("sphere grid needs latitudes >= 1 and longitudes >= 3");
  }
  std::vector<Vec3> directions;
  directions.reserve(2 + static_cast<std::size_t>(grid.latitudes) * grid.longitudes);
  directions.push_back(Vec3::UnitZ());
  for (int i = 1; i <= grid.latitudes; ++i) {
    const double polar = std::numbers::pi * i / (grid.latitudes + 1);
    for (int j = 0; j < grid.longitudes; ++j) {
      const double azimuth = 2.0 * std::numbers::pi * j / grid.longitudes;
      directions.emplace_back(std::sin(polar) * std::cos(azimuth),
                              std::sin(polar) * std::sin(azimuth), std::cos(polar));
    }
  }
  directions.push_back(-Vec3::UnitZ());
  return directions;
}

TriangleMesh supportMesh(const SschView& ssch, const SphereGrid& grid) {
  TriangleMesh mesh;
  const std::vector<Vec3> directions = sphereGridDirections(grid);
  mesh.vertices.reserve(directions.size());
  for (const Vec3& n : directions) {
    mesh.vertices.push_back(ssch.radius * n + ssch.points[supportIndex(ssch.points, n)]);  // eq. 32
  }
  // Grid connectivity: a fan at each pole, two triangles per quad between neighbouring rings.
  const auto rings = static_cast<std::uint32_t>(grid.latitudes);
  const auto columns = static_cast<std::uint32_t>(grid.longitudes);
  const auto at = [&](std::uint32_t ring, std::uint32_t column) {
    return 1 + ring * columns + column % columns;
  };
  const std::uint32_t south = static_cast<std::uint32_t>(directions.size()) - 1;
  for (std::uint32_t j = 0; j < columns; ++j) {
    mesh.triangles.push_back({0, at(0, j), at(0, j + 1)});
    for (std::uint32_t i = 0; i + 1 < rings; ++i) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    mesh.triangles.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
  }
  return mesh;
}

double enclosedVolume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    six_volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

}  // namespace ssch
