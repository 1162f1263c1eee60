// Writing triangle meshes as STL, OBJ or PLY (through assimp's exporter) for MeshLab or Blender.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ssch/support_mesh.hpp"

namespace ssch {

struct NamedMesh {
  std::string name;
  TriangleMesh mesh;
};

/// Writes the meshes to one file; the format follows the extension: .stl (binary), .obj, .ply
/// (binary). Each mesh keeps its name where the format has names (OBJ objects, STL solids).
/// The file is written atomically (temporary file, then rename). Throws InputError on an unknown
/// extension and std::runtime_error if writing fails.
void exportMeshes(const std::vector<NamedMesh>& meshes, const std::filesystem::path& file);

}  // namespace ssch
