// Writing triangle meshes as STL, OBJ or PLY (through assimp's exporter) for MeshLab or Blender.
#pragma once

#include <filesystem>
#include <set>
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
/// extension or if the file cannot be written (atomic_file.hpp), std::runtime_error if assimp
/// cannot export the meshes.
void exportMeshes(const std::vector<NamedMesh>& meshes, const std::filesystem::path& file);

/// The bytes exportMeshes writes to `file` (whose extension sets the format), for a caller that
/// writes several outputs as one (OutputFiles, atomic_file.hpp). Throws as exportMeshes does,
/// except for the write.
std::string meshFileContent(const std::vector<NamedMesh>& meshes,
                            const std::filesystem::path& file);

/// File names for meshes named after bodies, in a folder of exports. Body names come from URDFs
/// and models, which are untrusted: a name "../../x" must not write outside the folder. So each
/// name becomes one plain path component: '/', '\\' and control characters become '_', and "",
/// "." and ".." become "_". Two names that map to the same file (or differ only there) would
/// overwrite each other, so a file name given before gets "_2", "_3", ... appended.
class MeshFileNames {
 public:
  /// The file name for `name`, with `extension` (e.g. ".obj") appended.
  std::string operator()(const std::string& name, const std::string& extension);

 private:
  std::set<std::string> given_;
};

}  // namespace ssch
