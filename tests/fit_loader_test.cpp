// Tests of the fitter's mesh loading (assimp): formats, node transforms, Collada units and up
// axis, ignored points and lines, and the one-line errors on untrusted input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "support/scratch_dir.hpp"

namespace ssch::fit {
namespace {

namespace fs = std::filesystem;

class FitLoader : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& content) {
    return dir_.write(name, content);
  }

  test::ScratchDir dir_{"fit_loader_test"};
};

bool contains(const std::vector<Vec3>& points, const Vec3& p, double tolerance = 1e-6) {
  return std::any_of(points.begin(), points.end(),
                     [&](const Vec3& q) { return (q - p).norm() <= tolerance; });
}

std::string binaryStl(const std::vector<std::array<float, 9>>& triangles) {
  std::string out(80, ' ');
  const auto count = static_cast<std::uint32_t>(triangles.size());
  out.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    const float normal[3] = {0, 0, 1};
    out.append(reinterpret_cast<const char*>(normal), 12);
    out.append(reinterpret_cast<const char*>(t.data()), 36);
    out.append(2, '\0');
  }
  return out;
}

const char* kTetraObj =
    "# tetra with a point and a line\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 5 5\nv 6 6 6\n"
    "f 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n"
    "p 5\n"
    "l 5 6\n";

TEST_F(FitLoader, ReadsAsciiAndBinaryStlAndObj) {
  const fs::path ascii = write("t.stl",
                               "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                               "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  const LoadedMesh a = loadMesh(ascii);
  EXPECT_EQ(a.triangles(), 1u);
  EXPECT_TRUE(contains(a.vertices(), Vec3(1, 0, 0)));

  const fs::path binary =
      write("b.stl", binaryStl({{0, 0, 0, 2, 0, 0, 0, 3, 0}, {0, 0, 0, 0, 3, 0, 0, 0, 4}}));
  const LoadedMesh b = loadMesh(binary);
  EXPECT_EQ(b.triangles(), 2u);
  EXPECT_TRUE(contains(b.vertices(), Vec3(0, 0, 4)));
  EXPECT_EQ(prepareBody(b.vertices(), "b").vertices.size(), 4u);  // duplicates merged later

  const LoadedMesh obj = loadMesh(write("t.obj", kTetraObj));
  EXPECT_EQ(obj.triangles(), 4u);
  EXPECT_EQ(obj.ignored_points, 1u);
  EXPECT_EQ(obj.ignored_lines, 1u);
  EXPECT_FALSE(contains(obj.vertices(), Vec3(5, 5, 5)));  // used by the point and line only
  EXPECT_FALSE(contains(obj.vertices(), Vec3(6, 6, 6)));
  EXPECT_EQ(prepareBody(obj.vertices(), "t").vertices.size(), 4u);
  const std::string warning = ignoredPrimitivesWarning(obj);
  EXPECT_NE(warning.find("t.obj: ignored 1 point and 1 line primitives"), std::string::npos);
  EXPECT_EQ(warning.find('\n'), std::string::npos);
  EXPECT_TRUE(ignoredPrimitivesWarning(b).empty());
}

// A Collada file in centimetres, Z up, with nested node transforms and two instances.
std::string collada(const char* up_axis) {
  return std::string(
             "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
             "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
             "<asset><unit name=\"centimeter\" meter=\"0.01\"/><up_axis>") +
         up_axis +
         "</up_axis></asset>\n"
         "<library_geometries><geometry id=\"tri\" name=\"tri\"><mesh>\n"
         "<source id=\"tri-pos\"><float_array id=\"tri-pos-array\" count=\"9\">"
         "0 0 0 1 0 0 0 2 0</float_array>\n"
         "<technique_common><accessor source=\"#tri-pos-array\" count=\"3\" stride=\"3\">"
         "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
         "<vertices id=\"tri-vtx\"><input semantic=\"POSITION\" source=\"#tri-pos\"/></vertices>\n"
         "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#tri-vtx\" offset=\"0\"/>"
         "<p>0 1 2</p></triangles>\n"
         "</mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"scene\">\n"
         "<node id=\"a\" name=\"a\"><translate>10 20 30</translate>\n"
         "  <node id=\"b\" name=\"b\"><rotate>0 0 1 90</rotate>"
         "<instance_geometry url=\"#tri\"/></node>\n"
         "</node>\n"
         "<node id=\"c\" name=\"c\"><instance_geometry url=\"#tri\"/></node>\n"
         "</visual_scene></library_visual_scenes>\n"
         "<scene><instance_visual_scene url=\"#scene\"/></scene>\n"
         "</COLLADA>\n";
}

TEST_F(FitLoader, ColladaUnitsAndNodeTransformsAreHonoured) {
  const LoadedMesh mesh = loadMesh(write("z.dae", collada("Z_UP")));
  ASSERT_EQ(mesh.parts.size(), 2u);
  const std::vector<Vec3> v = mesh.vertices();
  EXPECT_EQ(v.size(), 6u);
  // Node b: rotate 90 degrees about z, then translate (10, 20, 30); centimetres to metres.
  EXPECT_TRUE(contains(v, Vec3(0.10, 0.20, 0.30)));
  EXPECT_TRUE(contains(v, Vec3(0.10, 0.21, 0.30)));
  EXPECT_TRUE(contains(v, Vec3(0.08, 0.20, 0.30)));
  // Node c: no transform.
  EXPECT_TRUE(contains(v, Vec3(0.01, 0.0, 0.0)));
  EXPECT_TRUE(contains(v, Vec3(0.0, 0.02, 0.0)));
  EXPECT_NE(mesh.parts[0].node.find("b"), std::string::npos);
}

TEST_F(FitLoader, ColladaUpAxisIsIgnoredUnlessAsked) {
  // Default (as RViz and MoveIt): Z_UP and Y_UP files give the same coordinates.
  const std::vector<Vec3> z = loadMesh(write("z.dae", collada("Z_UP"))).vertices();
  const std::vector<Vec3> y = loadMesh(write("y.dae", collada("Y_UP"))).vertices();
  ASSERT_EQ(z.size(), y.size());
  for (std::size_t i = 0; i < z.size(); ++i) EXPECT_LT((z[i] - y[i]).norm(), 1e-12);
  // With assimp's conversion a Z_UP file is turned into Y up: (x, y, z) -> (x, z, -y).
  LoadOptions options;
  options.collada_up_axis = true;
  const std::vector<Vec3> converted = loadMesh(write("z.dae", collada("Z_UP")), options).vertices();
  EXPECT_TRUE(contains(converted, Vec3(0.10, 0.30, -0.21)));
  EXPECT_TRUE(contains(converted, Vec3(0.0, 0.0, -0.02)));
}

TEST_F(FitLoader, ReadsPly) {
  const LoadedMesh mesh = loadMesh(write("t.ply",
                                         "ply\nformat ascii 1.0\nelement vertex 4\n"
                                         "property float x\nproperty float y\nproperty float z\n"
                                         "element face 2\nproperty list uchar int vertex_indices\n"
                                         "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                         "3 0 1 2\n3 0 2 3\n"));
  EXPECT_EQ(mesh.triangles(), 2u);
  EXPECT_EQ(prepareBody(mesh.vertices(), "t.ply").hull.size(), 4u);
}

void expectOneLineError(const fs::path& file, const std::string& what) {
  try {
    const LoadedMesh mesh = loadMesh(file);
    (void)prepareBody(mesh.vertices(), file.string());
    FAIL() << file << ": no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;  // starts with the file name
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST_F(FitLoader, BadInputGivesOneLineErrorsNamingTheFile) {
  expectOneLineError(dir_ / "missing.stl", "no such file");
  expectOneLineError(write("empty.stl", ""), "empty");
  expectOneLineError(dir_.path(), "not a regular file");
  expectOneLineError(write("garbage.stl", std::string("\x01\x02garbage\xff\xfe not a mesh")), "");
  expectOneLineError(write("nan.stl",
                           "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                           "vertex 1 0 0\nvertex nan 1 0\nendloop\nendfacet\nendsolid t\n"),
                     "");
  const float inf = INFINITY;
  expectOneLineError(write("inf.stl", binaryStl({{0, 0, 0, 1, 0, 0, 0, inf, 0}})), "not finite");
  expectOneLineError(
      write("same.stl", binaryStl({{1, 2, 3, 1, 2, 3, 1, 2, 3}, {1, 2, 3, 1, 2, 3, 1, 2, 3}})),
      "degenerate");
  expectOneLineError(write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"), "no triangles");
}

}  // namespace
}  // namespace ssch::fit
