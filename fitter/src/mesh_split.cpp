#include "ssch/fit/mesh_split.hpp"

#include <algorithm>
#include <map>

namespace ssch::fit {
namespace {

std::string leaf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string orIndex(const std::string& name, std::size_t index) {
  return name.empty() ? std::to_string(index) : name;
}

}  // namespace

std::optional<SplitMode> parseSplitMode(const std::string& text) {
  if (text == "link") return SplitMode::kLink;
  if (text == "file") return SplitMode::kFile;
  if (text == "node") return SplitMode::kNode;
  if (text == "mesh") return SplitMode::kMesh;
  return std::nullopt;
}

std::vector<MeshPiece> splitMesh(const LoadedMesh& mesh, SplitMode mode, const std::string& base) {
  std::vector<MeshPiece> out;
  if (mode == SplitMode::kLink || mode == SplitMode::kFile) {
    double rounding = 0.0;
    for (const MeshPart& part : mesh.parts) rounding = std::max(rounding, part.rounding);
    out.push_back({base, mesh.vertices(), rounding});
    return out;
  }
  std::map<std::string, std::size_t> node_piece;  // node path -> index in out (kNode)
  for (std::size_t k = 0; k < mesh.parts.size(); ++k) {
    const MeshPart& part = mesh.parts[k];
    if (mode == SplitMode::kMesh) {
      out.push_back({base + "_" + orIndex(leaf(part.node), k) + "_" + orIndex(part.mesh, k),
                     part.vertices, part.rounding});
      continue;
    }
    auto [it, added] = node_piece.try_emplace(part.node, out.size());
    if (added) out.push_back({base + "_" + orIndex(leaf(part.node), out.size()), {}});
    MeshPiece& piece = out[it->second];
    piece.vertices.insert(piece.vertices.end(), part.vertices.begin(), part.vertices.end());
    piece.rounding = std::max(piece.rounding, part.rounding);
  }
  return out;
}

}  // namespace ssch::fit
