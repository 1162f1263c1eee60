#include "ssch/mesh_export.hpp"

#include <assimp/scene.h>
#include <assimp/Exporter.hpp>

#include <algorithm>
#include <stdexcept>

#include "ssch/atomic_file.hpp"
#include "ssch/file_extension.hpp"
#include "ssch/ssch.hpp"

namespace ssch {
namespace {

// assimp exporter ids: binary STL, OBJ without a material file (one file: a .mtl would be a
// second one, named after the file), binary PLY.
const char* formatFor(const std::filesystem::path& file) {
  const std::string extension = lowerExtension(file);
  if (extension == ".stl") return "stlb";
  if (extension == ".obj") return "objnomtl";
  if (extension == ".ply") return "plyb";
  throw InputError(file.string() + ": unknown mesh format '" + extension +
                   "', expected .stl, .obj or .ply");
}

aiMesh* toAssimp(const NamedMesh& named) {
  auto* mesh = new aiMesh();
  mesh->mName = aiString(named.name);
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mMaterialIndex = 0;
  mesh->mNumVertices = static_cast<unsigned>(named.mesh.vertices.size());
  mesh->mVertices = new aiVector3D[mesh->mNumVertices];
  for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
    const Vec3& v = named.mesh.vertices[i];
    mesh->mVertices[i] = aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()),
                                    static_cast<ai_real>(v.z()));
  }
  mesh->mNumFaces = static_cast<unsigned>(named.mesh.triangles.size());
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    aiFace& face = mesh->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    std::copy(named.mesh.triangles[f].begin(), named.mesh.triangles[f].end(), face.mIndices);
  }
  return mesh;
}

}  // namespace

std::string meshFileContent(const std::vector<NamedMesh>& meshes,
                            const std::filesystem::path& file) {
  const char* format = formatFor(file);
  aiScene scene;  // owns and frees everything attached below
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMeshes = static_cast<unsigned>(meshes.size());
  scene.mMeshes = new aiMesh*[meshes.size()];
  scene.mRootNode = new aiNode("root");
  scene.mRootNode->mNumMeshes = scene.mNumMeshes;
  scene.mRootNode->mMeshes = new unsigned[meshes.size()];
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    scene.mMeshes[i] = toAssimp(meshes[i]);
    scene.mRootNode->mMeshes[i] = i;
  }
  // To memory, for the checked writer: assimp's own file writer ignores write errors, so a full
  // disk left a truncated mesh and success.
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, format);
  if (blob == nullptr) {
    throw std::runtime_error(file.string() + ": cannot export mesh: " + exporter.GetErrorString());
  }
  // The formats used here (OBJ without materials, STL, PLY) are one file; more would be lost.
  if (blob->next != nullptr)
    throw std::logic_error(std::string("mesh format ") + format + " writes two files");
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

void exportMeshes(const std::vector<NamedMesh>& meshes, const std::filesystem::path& file) {
  writeFileAtomically(file, meshFileContent(meshes, file));
}

std::string MeshFileNames::operator()(const std::string& name, const std::string& extension) {
  std::string safe = name;
  for (char& c : safe) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\' || byte < 0x20 || byte == 0x7f) c = '_';
  }
  if (safe.empty() || safe == "." || safe == "..")
    safe.assign(1, '_');  // GCC 12 -Wrestrict misfires on = "_"
  std::string file = safe + extension;
  for (int copy = 2; !given_.insert(file).second; ++copy) {
    file = safe + "_" + std::to_string(copy) + extension;
  }
  return file;
}

}  // namespace ssch
