// Inputs for the checker benchmark's FCL baseline: the triangle meshes of a model's bodies, read
// with assimp and placed in each body's own frame, so FCL checks the geometry the SSCH bodies
// were fitted to.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <vector>

#include "ssch/model.hpp"

namespace ssch::bench {

/// A triangle mesh: vertices and triangles as indices into them.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// All meshes of the file's scene, concatenated (assimp: triangulated, identical vertices joined,
/// node transforms ignored: the sample robot's STL and OBJ files have none). Throws
/// std::runtime_error when assimp cannot read the file or a face is not a triangle.
TriangleSoup loadMesh(const std::filesystem::path& file);

/// The mesh of every body of `model`, in the body's frame: the file is the body's
/// fit.source (relative to `model_dir`) and fit.link_origin {"xyz", "rpy"} the pose of the mesh
/// frame in the body's frame (p_body = Rz Ry Rx p_mesh + xyz). Throws std::runtime_error for a
/// body without fit.source.
std::vector<TriangleSoup> loadBodyMeshes(const Model& model,
                                         const std::filesystem::path& model_dir);

}  // namespace ssch::bench
