#include "ssch/support_mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <unistd.h>

#include <filesystem>

#include "oracle/brute_force_distance.hpp"
#include "ssch/mesh_export.hpp"
#include "ssch/volume.hpp"

namespace ssch {
namespace {

const std::vector<Vec3> kTetra = {{0, 0, 0}, {0.4, 0, 0}, {0, 0.3, 0}, {0, 0, 0.5}};

TEST(SupportMesh, VerticesLieOnTheSurface) {
  const TriangleMesh mesh = supportMesh({kTetra, 0.1}, {8, 16});
  EXPECT_EQ(mesh.vertices.size(), 2u + 8 * 16);
  EXPECT_EQ(mesh.triangles.size(), 2u * 16 * 8);
  for (const Vec3& v : mesh.vertices) {
    EXPECT_NEAR(oracle::bruteForcePointHullDistance(kTetra, v), 0.1, 1e-12);
  }
}

TEST(SupportMesh, VolumeApproachesTheExactVolumeFromBelow) {
  const double exact = volume({kTetra, 0.1});
  double previous = 0.0;
  for (int latitudes : {8, 32, 128}) {
    const double approx = enclosedVolume(supportMesh({kTetra, 0.1}, {latitudes, 2 * latitudes}));
    EXPECT_GT(approx, previous);
    EXPECT_LT(approx, exact);
    previous = approx;
  }
  EXPECT_NEAR(previous, exact, 0.01 * exact);
}

TEST(SupportMesh, RejectsABadGrid) {
  EXPECT_THROW(supportMesh({kTetra, 0.1}, {0, 16}), std::invalid_argument);
  EXPECT_THROW(supportMesh({kTetra, 0.1}, {4, 2}), std::invalid_argument);
}

class MeshExport : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshExport, WritesAFileAssimpReadsBack) {
  // One folder per format and process: ctest runs the formats in parallel.
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("ssch_support_mesh_test_" + std::string(GetParam() + 1) + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / (std::string("two") + GetParam());
  const TriangleMesh a = supportMesh({kTetra, 0.1}, {6, 12});
  const std::vector<Vec3> centre = {Vec3(1, 1, 1)};
  const TriangleMesh b = supportMesh({centre, 0.2}, {6, 12});
  exportMeshes({{"tetra", a}, {"ball", b}}, file);

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  std::size_t faces = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) faces += scene->mMeshes[i]->mNumFaces;
  EXPECT_EQ(faces, a.triangles.size() + b.triangles.size());
  // Nothing but the file itself is left in the folder (atomic write, no material file).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshExport, ::testing::Values(".stl", ".obj", ".ply"));

TEST(MeshFileNames, EveryNameIsOnePlainFileAndNoneIsGivenTwice) {
  MeshFileNames names;
  EXPECT_EQ(names("arm", ".obj"), "arm.obj");
  EXPECT_EQ(names("../../esc", ".obj"), ".._.._esc.obj");  // one component: no way out
  EXPECT_EQ(names("..", ".obj"), "_.obj");
  EXPECT_EQ(names(".", ".obj"), "__2.obj");  // "_" is given: "_" + "_2"
  EXPECT_EQ(names("", ".obj"), "__3.obj");
  EXPECT_EQ(names("a\\b\nc\x7f", ".obj"), "a_b_c_.obj");
  EXPECT_EQ(names("arm", ".obj"), "arm_2.obj");  // the same name again
  EXPECT_EQ(names("arm_2", ".obj"), "arm_2_2.obj");
  EXPECT_EQ(names("caf\xC3\xA9", ".obj"), "caf\xC3\xA9.obj");  // UTF-8 is kept
}

TEST(MeshExportErrors, UnknownExtensionIsAnInputError) {
  EXPECT_THROW(exportMeshes({}, std::filesystem::temp_directory_path() / "x.dxf"), InputError);
}

}  // namespace
}  // namespace ssch
