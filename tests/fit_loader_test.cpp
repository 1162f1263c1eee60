// Tests of the fitter's mesh loading (assimp): formats, node transforms, Collada units and up
// axis, ignored points and lines, and the one-line errors on untrusted input, including the
// broken geometry that assimp repairs and only logs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>
#include <assimp/DefaultLogger.hpp>

#include "ssch/fit/child_process.hpp"
#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "support/scratch_dir.hpp"
#include "test_random.hpp"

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

  const fs::path tetra = write("t.obj", kTetraObj);
  const LoadedMesh obj = loadMesh(tetra);
  EXPECT_EQ(obj.triangles(), 4u);
  EXPECT_EQ(obj.ignored_points, 1u);
  EXPECT_EQ(obj.ignored_lines, 1u);
  EXPECT_FALSE(contains(obj.vertices(), Vec3(5, 5, 5)));  // used by the point and line only
  EXPECT_FALSE(contains(obj.vertices(), Vec3(6, 6, 6)));
  EXPECT_EQ(prepareBody(obj.vertices(), "t").vertices.size(), 4u);
  const std::string warning = ignoredPrimitivesWarning(obj);
  EXPECT_EQ(warning,
            tetra.string() + ": ignored 1 point and 1 line (points and lines enclose no volume)");
  EXPECT_TRUE(ignoredPrimitivesWarning(b).empty());
  // Only the kinds present are named, with their plurals (panda's link6 has 19 lines).
  LoadedMesh counted;
  counted.source = "m.obj";
  counted.ignored_lines = 19;
  EXPECT_EQ(ignoredPrimitivesWarning(counted),
            "m.obj: ignored 19 lines (points and lines enclose no volume)");
  counted.ignored_points = 2;
  counted.ignored_lines = 0;
  EXPECT_EQ(ignoredPrimitivesWarning(counted),
            "m.obj: ignored 2 points (points and lines enclose no volume)");
}

// A binary STL stores every corner once per triangle; the loader keeps each position once. The
// oracle is built here from the float triples written. The loader tells positions apart by their
// bits, so a corner with a -0 is kept beside its +0 twin (the root-frame transform then makes
// both +0, and prepareBody merges them).
TEST_F(FitLoader, AnStlsRepeatedCornersAreKeptOnce) {
  test::Random random(17);
  using Bits = std::array<std::uint32_t, 3>;
  auto bits = [](float x, float y, float z) {
    const float p[3] = {x, y, z};
    Bits out;
    std::memcpy(out.data(), p, sizeof out);
    return out;
  };
  auto sortedUnique = [](std::vector<Bits> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  for (int trial = 0; trial < 20; ++trial) {
    // Corners drawn from a small pool, so that most repeat; a few coordinates are -0.
    std::vector<std::array<float, 3>> pool(random.integer(3, 60));
    for (auto& corner : pool) {
      for (float& c : corner) c = random.unit() < 0.1 ? -0.0f : static_cast<float>(random.unit());
    }
    std::vector<std::array<float, 9>> triangles(random.integer(1, 400));
    std::vector<Bits> written;    // as stored
    std::vector<Bits> as_values;  // -0 read as +0
    for (auto& triangle : triangles) {
      for (int k = 0; k < 3; ++k) {
        const auto& c = pool[random.integer(0, static_cast<int>(pool.size()) - 1)];
        std::copy(c.begin(), c.end(), triangle.begin() + 3 * k);
        written.push_back(bits(c[0], c[1], c[2]));
        as_values.push_back(bits(c[0] + 0.0f, c[1] + 0.0f, c[2] + 0.0f));
      }
    }

    const LoadedMesh mesh = loadMesh(write("r.stl", binaryStl(triangles)));
    ASSERT_EQ(mesh.parts.size(), 1u);
    EXPECT_EQ(mesh.triangles(), triangles.size());
    const std::vector<Vec3> loaded = mesh.vertices();
    EXPECT_EQ(loaded.size(), sortedUnique(written).size()) << "trial " << trial;
    std::vector<Bits> got;
    for (const Vec3& p : loaded) {
      got.push_back(
          bits(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    }
    EXPECT_EQ(sortedUnique(got), sortedUnique(as_values)) << "trial " << trial;
    if (sortedUnique(as_values).size() > 1) {  // a single point is refused as degenerate
      EXPECT_EQ(prepareBody(loaded, "r").vertices.size(), sortedUnique(as_values).size());
    }
  }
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

// A unit cube with quadrilateral faces: 6 polygons, 12 triangles.
const char* kCubeOff =
    "OFF\n# unit cube\n8 6 0\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";

TEST_F(FitLoader, ReadsOffAndCountsPolygonsByTheirTriangles) {
  const LoadedMesh mesh = loadMesh(write("cube.off", kCubeOff));
  EXPECT_EQ(mesh.triangles(), 12u);
  const std::vector<Vec3> vertices = mesh.vertices();
  EXPECT_EQ(vertices.size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(contains(vertices, Vec3(k & 1, (k >> 1) & 1, k >> 2)));
}

void appendLittleEndian(std::string& out, std::uint32_t value, int bytes) {
  for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((value >> (8 * k)) & 0xFFu));
}

// The unit tetrahedron as glTF 2.0: positions (4 x float VEC3) then indices (12 x uint16) in one
// buffer, mesh "tetra" on node "inner" (scale 2) under node "outer" (translation (1, 2, 3)).
std::string tetraBuffer() {
  const float positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string bytes(reinterpret_cast<const char*>(positions), sizeof positions);
  bytes.append(reinterpret_cast<const char*>(indices), sizeof indices);
  return bytes;
}

std::string tetraGltf(const std::string& buffer_uri) {
  return std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)") +
         R"("nodes":[{"name":"outer","translation":[1,2,3],"children":[1]},)" +
         R"({"name":"inner","mesh":0,"scale":[2,2,2]}],)" +
         R"("meshes":[{"name":"tetra","primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)" +
         R"("buffers":[{"byteLength":72)" + buffer_uri + "}]," +
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},)" +
         R"({"buffer":0,"byteOffset":48,"byteLength":24}],)" +
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3",)" +
         R"("min":[0,0,0],"max":[1,1,1]},{"bufferView":1,"componentType":5123,"count":12,)" +
         R"("type":"SCALAR"}]})";
}

// GLB: the 12-byte header, then the JSON chunk (padded with spaces to 4 bytes) and the BIN chunk.
std::string tetraGlb() {
  std::string json = tetraGltf("");
  json.append((4 - json.size() % 4) % 4, ' ');
  const std::string buffer = tetraBuffer();
  std::string out = "glTF";
  appendLittleEndian(out, 2, 4);
  appendLittleEndian(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + buffer.size()), 4);
  appendLittleEndian(out, static_cast<std::uint32_t>(json.size()), 4);
  out += "JSON" + json;
  appendLittleEndian(out, static_cast<std::uint32_t>(buffer.size()), 4);
  out += std::string("BIN\0", 4) + buffer;
  return out;
}

TEST_F(FitLoader, ReadsGltfAndGlbThroughTheirNodeTransforms) {
  write("tetra.bin", tetraBuffer());
  const std::vector<Vec3> expected = {{1, 2, 3}, {3, 2, 3}, {1, 4, 3}, {1, 2, 5}};
  for (const fs::path& file :
       {write("tetra.gltf", tetraGltf(R"(,"uri":"tetra.bin")")), write("tetra.glb", tetraGlb())}) {
    const LoadedMesh mesh = loadMesh(file);
    ASSERT_EQ(mesh.parts.size(), 1u) << file;
    EXPECT_EQ(mesh.parts[0].mesh, "tetra");
    EXPECT_EQ(mesh.parts[0].node, "outer/inner");
    EXPECT_EQ(mesh.triangles(), 4u);
    ASSERT_EQ(mesh.vertices().size(), 4u);
    for (const Vec3& p : expected) EXPECT_TRUE(contains(mesh.vertices(), p, 0.0)) << file;
  }
}

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const unsigned char byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// A ZIP archive of `files` (name, content), stored without compression: per file a local header
// and its bytes, then the central directory and its end record (PKWARE APPNOTE, version 2.0).
std::string storedZip(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out;
  std::string directory;
  for (const auto& [name, content] : files) {
    const auto offset = static_cast<std::uint32_t>(out.size());
    const auto size = static_cast<std::uint32_t>(content.size());
    auto header = [&](std::string& to, bool central) {
      appendLittleEndian(to, central ? 0x02014b50u : 0x04034b50u, 4);
      if (central) appendLittleEndian(to, 20, 2);  // made by
      for (const std::uint32_t field : {20u, 0u, 0u, 0u, 0x21u}) appendLittleEndian(to, field, 2);
      for (const std::uint32_t field : {crc32(content), size, size})
        appendLittleEndian(to, field, 4);
      appendLittleEndian(to, static_cast<std::uint32_t>(name.size()), 2);
      appendLittleEndian(to, 0, 2);  // extra field
      if (central) {
        for (int k = 0; k < 3; ++k) appendLittleEndian(to, 0, 2);  // comment, disk, attributes
        appendLittleEndian(to, 0, 4);
        appendLittleEndian(to, offset, 4);
      }
      to += name;
    };
    header(out, false);
    out += content;
    header(directory, true);
  }
  const auto directory_offset = static_cast<std::uint32_t>(out.size());
  out += directory;
  appendLittleEndian(out, 0x06054b50u, 4);
  const auto count = static_cast<std::uint32_t>(files.size());
  for (const std::uint32_t field : {0u, 0u, count, count}) appendLittleEndian(out, field, 2);
  appendLittleEndian(out, static_cast<std::uint32_t>(directory.size()), 4);
  appendLittleEndian(out, directory_offset, 4);
  appendLittleEndian(out, 0, 2);
  return out;
}

// 3MF: an OPC package (a ZIP) with the unit tetrahedron in millimetres, placed by a build item
// that scales it by 2 and moves it by (10, 20, 30).
std::string tetra3mf() {
  const std::string types =
      R"(<?xml version="1.0" encoding="UTF-8"?>)"
      R"(<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">)"
      R"(<Default Extension="rels" )"
      R"(ContentType="application/vnd.openxmlformats-package.relationships+xml"/>)"
      R"(<Default Extension="model" )"
      R"(ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>)";
  const std::string relationships =
      R"(<?xml version="1.0" encoding="UTF-8"?>)"
      R"(<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">)"
      R"(<Relationship Target="/3D/3dmodel.model" Id="rel0" )"
      R"(Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>)";
  const std::string model =
      R"(<?xml version="1.0" encoding="UTF-8"?>)"
      R"(<model unit="millimeter" xml:lang="en-US" )"
      R"(xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"><resources>)"
      R"(<object id="1" type="model"><mesh><vertices><vertex x="0" y="0" z="0"/>)"
      R"(<vertex x="1" y="0" z="0"/><vertex x="0" y="1" z="0"/><vertex x="0" y="0" z="1"/>)"
      R"(</vertices><triangles><triangle v1="0" v2="2" v3="1"/><triangle v1="0" v2="1" v3="3"/>)"
      R"(<triangle v1="0" v2="3" v3="2"/><triangle v1="1" v2="2" v3="3"/></triangles></mesh>)"
      R"(</object></resources><build><item objectid="1" transform="2 0 0 0 2 0 0 0 2 10 20 30"/>)"
      R"(</build></model>)";
  return storedZip({{"[Content_Types].xml", types},
                    {"_rels/.rels", relationships},
                    {"3D/3dmodel.model", model}});
}

// The build item's transform is applied; the file's unit is not (assimp drops it, and RViz and
// MoveIt, which read meshes through assimp too, show the numbers as metres: mesh_loader.hpp).
TEST_F(FitLoader, Reads3mfWithItsBuildTransformAndWithoutItsUnit) {
  const LoadedMesh mesh = loadMesh(write("tetra.3mf", tetra3mf()));
  EXPECT_EQ(mesh.triangles(), 4u);
  ASSERT_EQ(mesh.vertices().size(), 4u);
  for (const Vec3& p : {Vec3(10, 20, 30), Vec3(12, 20, 30), Vec3(10, 22, 30), Vec3(10, 20, 32)})
    EXPECT_TRUE(contains(mesh.vertices(), p, 0.0)) << p.transpose();
}

void expectOneLineError(const fs::path& file, const std::string& what,
                        const LoadOptions& options = {}) {
  try {
    const LoadedMesh mesh = loadMesh(file, options);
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
  // assimp quotes an STL it cannot parse from the bad number to the end of the file: 5 MB of it
  // became one error line. The line quotes at most 200 bytes of assimp's message.
  std::string big = "solid s\nfacet normal 0 0 1\nouter loop\nvertex abc 0 0\n";
  while (big.size() < 200000) big += "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  const fs::path big_file = write("big.stl", big + "endsolid s\n");
  try {
    (void)loadMesh(big_file);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), big_file.string().size() + 300) << e.what();
  }
}

// assimp repairs these and only logs it (mesh_loader.cpp, ImportLog): each must be an error.
TEST_F(FitLoader, GeometryThatAssimpRepairsIsAnError) {
  std::string clamped = kCubeOff;  // the last face's last index, 7, past the last vertex
  clamped.resize(clamped.size() - 2);
  clamped += "8\n";
  expectOneLineError(write("clamped.off", clamped), "broken geometry: OFF: Vertex index is out");
  // Shorter than its header: assimp pads it with zero vertices and empty faces (and its own
  // triangulation, which loadMesh does not run, would abort on those).
  expectOneLineError(write("short.off", std::string(kCubeOff).substr(0, 40)),
                     "broken geometry: OFF: The number of verts in the header is incorrect");
  std::string dropped = tetraGltf(R"(,"uri":"dropped.bin")");
  std::string buffer = tetraBuffer();
  buffer[buffer.size() - 2] = 9;  // the last triangle's last index: vertex 9 of 4
  write("dropped.bin", buffer);
  expectOneLineError(write("dropped.gltf", dropped),
                     "broken geometry: Some faces had out-of-range");
}

// assimp 5.2 aborts on its own assertions, crashes or loops forever on some hostile files;
// loadMesh reads in a child process, so each of those is an error line, not the end of the program.
TEST_F(FitLoader, AReaderThatCrashesOrLoopsIsAnError) {
  // A 3MF whose model part no longer matches its CRC: assimp's zip reader asserts (SIGABRT).
  std::string corrupted = tetra3mf();
  corrupted[corrupted.find("x=\"1\"") + 3] = '2';
  expectOneLineError(write("crc.3mf", corrupted), "assimp crashed reading the file (Aborted)");
  if (childUnderSanitizer()) {
    std::printf("the SIGSEGV case is not run under Address- or ThreadSanitizer, which report it\n");
  } else {
    // Found by random byte edits of kCubeOff: a byte 0x9f in a face line makes assimp's OFF
    // reader crash (SIGSEGV).
    expectOneLineError(write("segv.off", std::string("OFF\n# cu1 0 0\n1 1 0\n0 1 0\n0\x9f"
                                                     "0 1\n"
                                                     "1777 0 1\n1 1 1")),
                       "assimp crashed reading the file (Segmentation fault)");
  }
  // Found the same way: a PLY header cut short after a broken property line makes assimp's PLY
  // reader loop forever.
  LoadOptions quick;
  quick.reader_cpu_seconds = 0.2;
  expectOneLineError(write("loop.ply",
                           "ply\nformat ascii 1.0\nelement vertex 4\n"
                           "propert5y flproperty float y\nproperty float z\nele"),
                     "assimp did not finish reading the file within 0.2 s of CPU", quick);
}

// loadMeshes reads side by side what loadMesh reads one by one: the oracle is loadMesh itself,
// file by file, for meshes and for failures found before the fork and in the reader (a crash).
TEST_F(FitLoader, ManyFilesReadSideBySideAsOneByOne) {
  std::string corrupted = tetra3mf();
  corrupted[corrupted.find("x=\"1\"") + 3] = '2';
  const std::vector<fs::path> files = {
      write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nl 1 2\n"),
      dir_ / "missing.stl",
      write("crc.3mf", corrupted),
      write("b.stl", binaryStl({{0, 0, 0, 2, 0, 0, 0, 2, 0}, {0, 0, 0, 0, 0, 2, 2, 0, 0}})),
      write("empty.ply", ""),
      write("cube.off", kCubeOff),
  };
  // No looping reader here: its CPU budget would be every reader's, and under ThreadSanitizer
  // a plain OBJ took more than 0.2 s (runInChildren's CPU budget: ChildProcess tests).
  LoadOptions options;
  auto summary = [](const LoadedMesh& mesh) {
    return std::to_string(mesh.vertices().size()) + " vertices, " +
           std::to_string(mesh.triangles()) + " triangles, " + std::to_string(mesh.ignored_lines) +
           " lines";
  };
  std::vector<std::string> expected;  // "vertices" or the error line, from loadMesh
  for (const fs::path& file : files) {
    try {
      expected.push_back(summary(loadMesh(file, options)));
    } catch (const InputError& e) {
      expected.push_back(std::string("error: ") + e.what());
    }
  }
  EXPECT_EQ(expected[0], "4 vertices, 2 triangles, 1 lines");
  EXPECT_EQ(expected[5], "8 vertices, 12 triangles, 0 lines");
  for (int parallel : {1, 3, 8}) {
    options.parallel_reads = parallel;
    const std::vector<MeshRead> reads = loadMeshes(files, options);
    ASSERT_EQ(reads.size(), files.size());
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::string got;
      try {
        if (reads[i].error) std::rethrow_exception(reads[i].error);
        got = summary(reads[i].mesh);
        EXPECT_EQ(reads[i].mesh.vertices(), loadMesh(files[i], options).vertices());
      } catch (const InputError& e) {
        got = std::string("error: ") + e.what();
      }
      EXPECT_EQ(got, expected[i]) << files[i] << " with " << parallel << " at a time";
    }
  }
}

// A header may declare far more elements than its file holds: the reader's memory budget
// (mesh_loader.cpp, limitMemory) stops it. Before it, this 44-byte file took 3.5 GB and 14 s.
TEST_F(FitLoader, AHeaderDeclaringHundredsOfMillionsOfVerticesIsRefusedFast) {
  if (childUnderSanitizer()) GTEST_SKIP() << "no memory budget under Address- or ThreadSanitizer";
  expectOneLineError(write("big.off", "OFF\n300000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                     "cannot read the mesh: it needs more memory than 1024 MiB");
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 1536L * 1024) << "KiB, the largest child";
}

TEST_F(FitLoader, FilesAMeshNamesOpenOnlyIfTheyAreRegularFiles) {
  // An OBJ's material library on a FIFO blocked the reader until its 600 s wall-clock budget
  // ran out: now it is a missing material file (assimp warns and reads the geometry).
  const fs::path fifo = dir_ / "fifo.mtl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  const LoadedMesh mesh = loadMesh(write("fifo.obj", std::string("mtllib fifo.mtl\n") + kTetraObj));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
  EXPECT_EQ(mesh.triangles(), 4u);
  // A material library that is a regular file still opens (its name reaches the mesh).
  write("red.mtl", "newmtl red\nKd 1 0 0\n");
  EXPECT_EQ(loadMesh(write("red.obj", std::string("mtllib red.mtl\nusemtl red\n") + kTetraObj))
                .triangles(),
            4u);
}

// Seeded random byte edits (overwrite, delete, insert, truncate) of small valid files of six
// formats: every one gives a mesh or a one-line InputError naming the file, and never a reader
// that stopped with an exit code (a sanitizer report in the child). Measured before the child
// process: 16 of 3000 such edits killed the program (15 3MF aborts, 1 OFF crash).
TEST_F(FitLoader, RandomByteEditsNeverCrashTheCaller) {
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"off", kCubeOff},
      {"glb", tetraGlb()},
      {"3mf", tetra3mf()},
      {"obj", kTetraObj},
      {"stl", binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 1, 0, 0, 0, 1}})},
      {"ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
       "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 3\n"}};
  LoadOptions quick;  // some edits make assimp loop forever
  quick.reader_cpu_seconds = 0.2;
  test::Random random(2026);
  int meshes = 0;
  int errors = 0;
  int crashes = 0;
  int hangs = 0;
  for (int k = 0; k < 600; ++k) {
    const auto& [extension, valid] = seeds[static_cast<std::size_t>(k) % seeds.size()];
    std::string bytes = valid;
    for (int edit = random.integer(1, 8); edit > 0 && !bytes.empty(); --edit) {
      const auto at =
          static_cast<std::size_t>(random.integer(0, static_cast<int>(bytes.size()) - 1));
      switch (random.integer(0, 3)) {
        case 0:
          bytes[at] = static_cast<char>(random.integer(0, 255));
          break;
        case 1:
          bytes.erase(at, static_cast<std::size_t>(random.integer(1, 16)));
          break;
        case 2:
          bytes.insert(at, 1, "0123456789 -.\n"[random.integer(0, 13)]);
          break;
        default:
          bytes.resize(at);
      }
    }
    const fs::path file = write("edit" + std::to_string(k) + "." + extension, bytes);
    try {
      (void)loadMesh(file, quick);
      ++meshes;
    } catch (const InputError& e) {
      ++errors;
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.find("stopped with exit code"), std::string::npos) << message;
      crashes += message.find("assimp crashed") != std::string::npos;
      hangs += message.find("did not finish") != std::string::npos;
    }
  }
  std::printf("600 edited files: %d meshes, %d one-line errors (%d crashes, %d hangs of assimp)\n",
              meshes, errors, crashes, hangs);
}

// loadMesh uses the application's assimp logger if there is one and leaves none behind if not.
TEST_F(FitLoader, LeavesAssimpsLoggerAsItFoundIt) {
  const fs::path cube = write("cube.off", kCubeOff);
  ASSERT_TRUE(Assimp::DefaultLogger::isNullLogger());
  (void)loadMesh(cube);
  EXPECT_TRUE(Assimp::DefaultLogger::isNullLogger());
  Assimp::Logger* own = Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
  (void)loadMesh(cube);
  EXPECT_EQ(Assimp::DefaultLogger::get(), own);
  Assimp::DefaultLogger::kill();
}

}  // namespace
}  // namespace ssch::fit
