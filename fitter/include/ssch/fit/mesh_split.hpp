// How a loaded mesh file becomes bodies (--split): one body per file, per node or per mesh
// instance. The loader keeps every (node, mesh) instance apart (mesh_loader.hpp), so this is a
// grouping of LoadedMesh::parts; bodies keep the file's node-tree order.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ssch/fit/mesh_loader.hpp"

namespace ssch::fit {

/// kLink is the URDF default (one body per link); for a URDF, kFile is one body per collision
/// element, kNode and kMesh split mesh elements further. For mesh inputs kFile is the default.
enum class SplitMode { kLink, kFile, kNode, kMesh };

/// "link", "file", "node", "mesh"; nullopt otherwise.
std::optional<SplitMode> parseSplitMode(const std::string& text);

struct MeshPiece {
  std::string name;  ///< `base`, or `base`_NODE (kNode), or `base`_NODE_MESH (kMesh)
  std::vector<Vec3> vertices;
  double rounding = 0.0;  ///< the largest MeshPart::rounding of its parts
};

/// The pieces of `mesh` for `mode` (kLink and kFile: one piece named `base`). NODE is the last
/// name of the node path, MESH the aiMesh's name; an empty one is replaced by the piece's index.
/// Names are not made unique here (see uniqueName in fitter.hpp).
std::vector<MeshPiece> splitMesh(const LoadedMesh& mesh, SplitMode mode, const std::string& base);

}  // namespace ssch::fit
