// See checker_bench_support.hpp.
#include "bench/checker_bench_support.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <map>
#include <stdexcept>
#include <string>

#include "ssch/kinematics.hpp"

namespace ssch::bench {
namespace {

Vec3 vectorAt(const nlohmann::json& origin, const char* key) {
  if (!origin.contains(key)) return Vec3::Zero();
  const nlohmann::json& v = origin.at(key);
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}

}  // namespace

TriangleSoup loadMesh(const std::filesystem::path& file) {
  Assimp::Importer importer;
  // DropNormals removes the STL face normals, so that JoinIdenticalVertices welds by position.
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_DropNormals);
  if (scene == nullptr) {
    throw std::runtime_error("cannot read mesh " + file.string() + ": " +
                             importer.GetErrorString());
  }
  TriangleSoup mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) {
        throw std::runtime_error("mesh " + file.string() + ": a face is not a triangle");
      }
      mesh.triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                                offset + static_cast<int>(face.mIndices[1]),
                                offset + static_cast<int>(face.mIndices[2])});
    }
  }
  if (mesh.triangles.empty()) throw std::runtime_error("mesh " + file.string() + " is empty");
  return mesh;
}

std::vector<TriangleSoup> loadBodyMeshes(const Model& model,
                                         const std::filesystem::path& model_dir) {
  std::map<std::string, TriangleSoup> files;
  std::vector<TriangleSoup> meshes;
  for (const Body& body : model.bodies) {
    if (!body.fit.is_object() || !body.fit.contains("source")) {
      throw std::runtime_error("body '" + body.name + "' has no fit.source");
    }
    const std::string source = body.fit.at("source").get<std::string>();
    auto it = files.find(source);
    if (it == files.end()) it = files.emplace(source, loadMesh(model_dir / source)).first;
    Origin origin;
    if (body.fit.contains("link_origin")) {
      origin.xyz = vectorAt(body.fit.at("link_origin"), "xyz");
      origin.rpy = vectorAt(body.fit.at("link_origin"), "rpy");
    }
    const Pose pose = originPose(origin);
    TriangleSoup mesh = it->second;
    for (Eigen::Vector3d& p : mesh.vertices) p = pose * p;
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

}  // namespace ssch::bench
