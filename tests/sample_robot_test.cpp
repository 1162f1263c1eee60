// Tests of the sample robot data/humanoid: the URDF and meshes (scripts/generate_humanoid.py)
// and the collision model fitted from them (ssch-fit, see README "The sample robot").
//
// Everything here is an oracle independent of ssch's geometry code: the URDF is read by a small
// string scan, the meshes by assimp, and containment is decided with CGAL's exact QP solver.
// Only ssch::readModel (the JSON reader) is used, to check that the model parses.
//
// Merged links: the generator writes every mesh in its own link's frame (collision origins are
// the identity), and ssch-fit records in fit.link_origin {"xyz", "rpy"} the pose of the link
// frame in the body's model frame (p_frame = Rz(y) Ry(p) Rx(r) p_link + xyz); it is the identity
// except for links on fixed joints.
#include <CGAL/Gmpzf.h>
#include <CGAL/Homogeneous.h>
#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>
#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "oracle/exact_points.hpp"
#include "ssch/model_json.hpp"
#include "support/source_dir.hpp"

namespace {

namespace fs = std::filesystem;

fs::path humanoidDir() {
  return ssch::test::sourceDir() / "data" / "humanoid";
}

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// A minimal URDF scan: <link> and <joint> blocks, attributes by name. Enough for a generated
// file with double-quoted attributes.

std::optional<std::string> attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) {
    return std::nullopt;
  }
  const std::size_t begin = at + key.size();
  const std::size_t end = tag.find('"', begin);
  return tag.substr(begin, end - begin);
}

/// The first tag `<name ...>` inside `block`, or "" when there is none.
std::string tagIn(const std::string& block, const std::string& name) {
  const std::size_t at = block.find("<" + name + " ");
  if (at == std::string::npos) {
    return "";
  }
  return block.substr(at, block.find('>', at) - at + 1);
}

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: " << text;
  return v;
}

Eigen::Vector3d vector3(const std::optional<std::string>& text) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (!text) {
    return v;
  }
  std::istringstream in(*text);
  std::string token;
  for (int i = 0; i < 3; ++i) {
    in >> token;
    v[i] = number(token);
  }
  return v;
}

Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d originPose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rpyMatrix(rpy);
  t.translation() = xyz;
  return t;
}

struct UrdfMimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // URDF default
  double lower = 0.0, upper = 0.0, velocity = 0.0;
  std::optional<UrdfMimic> mimic;
};

struct Urdf {
  std::vector<std::string> links;
  std::map<std::string, std::string> collision_mesh;  // link -> filename
  std::vector<UrdfJoint> joints;
};

/// Blocks `<name ...> ... </name>` (or self-closing `<name .../>`) in document order.
std::vector<std::string> blocks(const std::string& text, const std::string& name) {
  std::vector<std::string> out;
  const std::string open = "<" + name + " ";
  const std::string close = "</" + name + ">";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const std::size_t tag_end = text.find('>', at);
    if (text[tag_end - 1] == '/') {
      out.push_back(text.substr(at, tag_end - at + 1));
    } else {
      const std::size_t end = text.find(close, at);
      out.push_back(text.substr(at, end + close.size() - at));
    }
  }
  return out;
}

Urdf readUrdf(const fs::path& file) {
  const std::string text = readText(file);
  Urdf urdf;
  for (const std::string& block : blocks(text, "link")) {
    const std::string name = attribute(tagIn(block, "link"), "name").value_or("");
    urdf.links.push_back(name);
    const std::size_t collision = block.find("<collision");
    if (collision != std::string::npos) {
      const std::string mesh = tagIn(block.substr(collision), "mesh");
      urdf.collision_mesh[name] = attribute(mesh, "filename").value_or("");
    }
  }
  for (const std::string& block : blocks(text, "joint")) {
    UrdfJoint j;
    const std::string head = tagIn(block, "joint");
    j.name = attribute(head, "name").value_or("");
    j.type = attribute(head, "type").value_or("");
    j.parent = attribute(tagIn(block, "parent"), "link").value_or("");
    j.child = attribute(tagIn(block, "child"), "link").value_or("");
    const std::string origin = tagIn(block, "origin");
    j.xyz = vector3(attribute(origin, "xyz"));
    j.rpy = vector3(attribute(origin, "rpy"));
    const std::string axis = tagIn(block, "axis");
    if (!axis.empty()) {
      j.axis = vector3(attribute(axis, "xyz"));
    }
    const std::string limit = tagIn(block, "limit");
    if (!limit.empty()) {
      j.lower = number(attribute(limit, "lower").value_or("0"));
      j.upper = number(attribute(limit, "upper").value_or("0"));
      j.velocity = number(attribute(limit, "velocity").value_or("0"));
    }
    const std::string mimic = tagIn(block, "mimic");
    if (!mimic.empty()) {
      j.mimic = UrdfMimic{attribute(mimic, "joint").value_or(""),
                          number(attribute(mimic, "multiplier").value_or("1")),
                          number(attribute(mimic, "offset").value_or("0"))};
    }
    urdf.joints.push_back(j);
  }
  return urdf;
}

/// For every link: the model frame it belongs to (links on fixed joints are merged into their
/// parent's frame) and its pose in that frame.
std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> linkFrames(const Urdf& urdf) {
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> out;
  std::set<std::string> children;
  for (const UrdfJoint& j : urdf.joints) {
    children.insert(j.child);
  }
  for (const std::string& link : urdf.links) {
    if (children.count(link) == 0) {
      out[link] = {link, Eigen::Isometry3d::Identity()};  // the root
    }
  }
  // Joints are written parent-first by the generator; iterate until stable to be safe.
  for (std::size_t pass = 0; pass < urdf.joints.size(); ++pass) {
    for (const UrdfJoint& j : urdf.joints) {
      if (out.count(j.child) != 0 || out.count(j.parent) == 0) {
        continue;
      }
      if (j.type == "fixed") {
        const auto& [frame, pose] = out.at(j.parent);
        out[j.child] = {frame, pose * originPose(j.xyz, j.rpy)};
      } else {
        out[j.child] = {j.child, Eigen::Isometry3d::Identity()};
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Meshes

struct Mesh {
  std::vector<std::array<float, 3>> vertices;  // as assimp read them
  std::vector<std::array<unsigned, 3>> faces;  // indices into `vertices`
  bool ok = false;
  std::string error;
};

Mesh loadMesh(const fs::path& file) {
  Mesh mesh;
  Assimp::Importer importer;
  // DropNormals only removes STL face normals so that JoinIdenticalVertices can weld by position.
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_DropNormals);
  if (scene == nullptr) {
    mesh.error = importer.GetErrorString();
    return mesh;
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const auto offset = static_cast<unsigned>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      mesh.vertices.push_back({am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z});
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      if (am->mFaces[f].mNumIndices != 3) {
        mesh.error = "a face is not a triangle";
        return mesh;
      }
      mesh.faces.push_back({offset + am->mFaces[f].mIndices[0], offset + am->mFaces[f].mIndices[1],
                            offset + am->mFaces[f].mIndices[2]});
    }
  }
  mesh.ok = true;
  return mesh;
}

/// Welds vertices with bit-identical coordinates (independent of what assimp joined).
Mesh welded(const Mesh& mesh) {
  Mesh out;
  out.ok = mesh.ok;
  std::map<std::array<float, 3>, unsigned> index;
  std::vector<unsigned> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto [it, inserted] =
        index.emplace(mesh.vertices[i], static_cast<unsigned>(out.vertices.size()));
    if (inserted) {
      out.vertices.push_back(mesh.vertices[i]);
    }
    remap[i] = it->second;
  }
  for (const auto& f : mesh.faces) {
    out.faces.push_back({remap[f[0]], remap[f[1]], remap[f[2]]});
  }
  return out;
}

Eigen::Vector3d toVec(const std::array<float, 3>& v) {
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

// ---------------------------------------------------------------------------------------------
// Exact point-to-hull distance: CGAL's exact QP solver (Gmpzf arithmetic, double filtered
// pricing) on double input points taken as they are (homogenising coordinate 1).

using ExactType = CGAL::Gmpzf;
using InputKernel = CGAL::Homogeneous<double>;
using CgalPoint = InputKernel::Point_3;
using DistanceTraits = CGAL::Polytope_distance_d_traits_3<InputKernel, ExactType, double>;
using PolytopeDistance = CGAL::Polytope_distance_d<DistanceTraits>;

struct ContainmentResult {
  bool inside = false;    // exact: squared distance <= radius^2
  double distance = 0.0;  // rounded, for the report
};

ContainmentResult exactContainment(const Eigen::Vector3d& x, const std::vector<CgalPoint>& hull,
                                   double radius) {
  const CgalPoint p(x.x(), x.y(), x.z(), 1.0);
  PolytopeDistance pd(&p, &p + 1, hull.begin(), hull.end());
  const ExactType num = pd.squared_distance_numerator();
  const ExactType den = pd.squared_distance_denominator();
  const ExactType r(radius);
  ContainmentResult res;
  res.inside = CGAL::is_positive(den) && num <= r * r * den;
  res.distance = std::sqrt(std::max(CGAL::to_double(num) / CGAL::to_double(den), 0.0));
  if (!res.inside) {
    // Polytope_distance_d misjudges some degenerate inputs: the fitted torso3 (8 points, faces
    // exactly z = const) has a vertex exactly r above its top face, which it reported outside.
    // A point it calls outside is decided by the oracle's exact GJK (Gmpzf; no ssch code).
    std::vector<ssch::oracle::ExactPoint> exact_hull;
    for (const CgalPoint& q : hull) {
      exact_hull.push_back({CGAL::Gmpzf(CGAL::to_double(q.hx())),
                            CGAL::Gmpzf(CGAL::to_double(q.hy())),
                            CGAL::Gmpzf(CGAL::to_double(q.hz()))});
    }
    const ssch::oracle::ExactSquaredDistance d = ssch::oracle::exactSquaredHullDistance(
        exact_hull, {{CGAL::Gmpzf(x.x()), CGAL::Gmpzf(x.y()), CGAL::Gmpzf(x.z())}});
    res.inside = d.num <= r * r * d.den;
  }
  return res;
}

// ---------------------------------------------------------------------------------------------

class SampleRobot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new ssch::Model(ssch::readModel(humanoidDir() / "model.json"));
    urdf_ = new Urdf(readUrdf(humanoidDir() / "humanoid.urdf"));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete urdf_;
    model_ = nullptr;
    urdf_ = nullptr;
  }
  static ssch::Model* model_;
  static Urdf* urdf_;
};

ssch::Model* SampleRobot::model_ = nullptr;
Urdf* SampleRobot::urdf_ = nullptr;

TEST_F(SampleRobot, ModelParsesWithTheExpectedStructure) {
  const ssch::Model& m = *model_;
  EXPECT_EQ(m.name, "humanoid");
  EXPECT_EQ(m.units, "m");
  EXPECT_EQ(m.bodies.size(), 26u);
  EXPECT_EQ(m.frames.size(), 21u);
  int joints = 0;
  int mimics = 0;
  for (const ssch::Frame& f : m.frames) {
    if (f.joint) {
      ++joints;
      EXPECT_EQ(f.joint->name, f.name);
      if (f.joint->mimic) {
        ++mimics;
        EXPECT_EQ(f.name, "torso2");
        EXPECT_EQ(f.joint->mimic->joint, "torso1");
        EXPECT_EQ(f.joint->mimic->multiplier, -1.0);
        EXPECT_EQ(f.joint->mimic->offset, 0.0);
      }
      // Sweep operators: circ2 on the first three joints of each limb (arms, neck), circ1 on the
      // torso (data/humanoid/fit-config.json, see README for the measurement behind it) and on
      // the distal arm joints.
      const bool distal = (f.name.size() == 5 && f.name.compare(1, 3, "Arm") == 0 &&
                           f.name[4] >= '3' && f.name[4] <= '6') ||
                          f.name.compare(0, 5, "torso") == 0;
      EXPECT_EQ(ssch::toString(f.joint->sweep), distal ? "circ1" : "circ2") << f.name;
      EXPECT_EQ(f.joint->acceleration.value_or(0.0), 20.0);
      EXPECT_EQ(f.joint->deceleration.value_or(0.0), 20.0);
    } else {
      EXPECT_EQ(f.name, "base");
      EXPECT_TRUE(f.parent.empty());
    }
  }
  EXPECT_EQ(joints, 20);
  EXPECT_EQ(mimics, 1);

  // Every pair of bodies in identical or parent/child frames is ignored, with a reason.
  std::map<std::string, std::string> parent;
  for (const ssch::Frame& f : m.frames) {
    parent[f.name] = f.parent;
  }
  std::set<std::pair<std::string, std::string>> ignored;
  for (const ssch::IgnorePair& p : m.ignore_pairs) {
    EXPECT_TRUE(p.reason == "adjacent" || p.reason == "overlap at zero configuration") << p.reason;
    ignored.insert({p.body_a, p.body_b});
    ignored.insert({p.body_b, p.body_a});
  }
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    for (std::size_t k = i + 1; k < m.bodies.size(); ++k) {
      const std::string& a = m.bodies[i].frame;
      const std::string& b = m.bodies[k].frame;
      if (a == b || parent[a] == b || parent[b] == a) {
        EXPECT_TRUE(ignored.count({m.bodies[i].name, m.bodies[k].name}))
            << m.bodies[i].name << " - " << m.bodies[k].name;
      }
    }
  }
  // The hands must never be ignored: the demo brings them together.
  EXPECT_FALSE(ignored.count({"lHand", "rHand"}));
}

TEST_F(SampleRobot, JointsAndBodiesMatchTheUrdf) {
  const ssch::Model& m = *model_;
  const Urdf& urdf = *urdf_;
  std::map<std::string, const UrdfJoint*> by_name;
  int movable = 0;
  for (const UrdfJoint& j : urdf.joints) {
    by_name[j.name] = &j;
    movable += j.type != "fixed" ? 1 : 0;
  }
  EXPECT_EQ(movable, 20);
  EXPECT_EQ(urdf.collision_mesh.size(), 26u);
  const auto frames = linkFrames(urdf);
  ASSERT_EQ(frames.size(), urdf.links.size()) << "the URDF is not one tree";

  for (const ssch::Frame& f : m.frames) {
    if (!f.joint) {
      continue;
    }
    SCOPED_TRACE(f.name);
    ASSERT_TRUE(by_name.count(f.joint->name));
    const UrdfJoint& j = *by_name.at(f.joint->name);
    EXPECT_EQ(j.child, f.name);
    EXPECT_EQ(j.type, ssch::toString(f.joint->type));
    EXPECT_DOUBLE_EQ(j.lower, f.joint->lower);
    EXPECT_DOUBLE_EQ(j.upper, f.joint->upper);
    EXPECT_DOUBLE_EQ(j.velocity, f.joint->velocity);
    EXPECT_LT(j.lower, j.upper);
    EXPECT_GE(j.velocity, 1.5);
    EXPECT_LE(j.velocity, 3.0);
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-15);
    EXPECT_LT((j.axis - f.joint->axis).norm(), 1e-15);
    ASSERT_EQ(j.mimic.has_value(), f.joint->mimic.has_value());
    if (j.mimic) {
      EXPECT_EQ(j.mimic->joint, f.joint->mimic->joint);
      EXPECT_DOUBLE_EQ(j.mimic->multiplier, f.joint->mimic->multiplier);
      EXPECT_DOUBLE_EQ(j.mimic->offset, f.joint->mimic->offset);
    }
    // The frame hangs off the frame of the URDF parent link, at the composed fixed origins.
    const auto& [parent_frame, parent_pose] = frames.at(j.parent);
    EXPECT_EQ(f.parent, parent_frame);
    const Eigen::Isometry3d expected = parent_pose * originPose(j.xyz, j.rpy);
    const Eigen::Isometry3d actual = originPose(f.origin.xyz, f.origin.rpy);
    EXPECT_LT((expected.translation() - actual.translation()).norm(), 1e-12);
    EXPECT_LT((expected.linear() - actual.linear()).norm(), 1e-12);
  }

  for (const ssch::Body& b : m.bodies) {
    SCOPED_TRACE(b.name);
    ASSERT_TRUE(urdf.collision_mesh.count(b.name)) << "no URDF link with collision geometry";
    EXPECT_EQ(b.fit.at("source").get<std::string>(), urdf.collision_mesh.at(b.name));
    const auto& [frame, pose] = frames.at(b.name);
    EXPECT_EQ(b.frame, frame);
    const auto& mo = b.fit.at("link_origin");
    const Eigen::Isometry3d recorded =
        originPose(Eigen::Vector3d(mo.at("xyz")[0].get<double>(), mo.at("xyz")[1].get<double>(),
                                   mo.at("xyz")[2].get<double>()),
                   Eigen::Vector3d(mo.at("rpy")[0].get<double>(), mo.at("rpy")[1].get<double>(),
                                   mo.at("rpy")[2].get<double>()));
    EXPECT_LT((recorded.translation() - pose.translation()).norm(), 1e-12);
    EXPECT_LT((recorded.linear() - pose.linear()).norm(), 1e-12);
  }
}

TEST_F(SampleRobot, EveryBodyContainsItsMeshExactly) {
  std::map<std::string, Mesh> cache;
  double min_slack = std::numeric_limits<double>::infinity();
  double max_slack = -std::numeric_limits<double>::infinity();
  std::size_t checked = 0;
  std::printf("%-10s %8s %6s %10s %12s %12s\n", "body", "vertices", "points", "radius", "min slack",
              "max slack");
  for (const ssch::Body& b : model_->bodies) {
    SCOPED_TRACE(b.name);
    const std::string source = b.fit.at("source").get<std::string>();
    if (!cache.count(source)) {
      cache[source] = loadMesh(humanoidDir() / source);
    }
    const Mesh& mesh = cache.at(source);
    ASSERT_TRUE(mesh.ok) << mesh.error;
    const auto& mo = b.fit.at("link_origin");
    const Eigen::Isometry3d pose =
        originPose(Eigen::Vector3d(mo.at("xyz")[0].get<double>(), mo.at("xyz")[1].get<double>(),
                                   mo.at("xyz")[2].get<double>()),
                   Eigen::Vector3d(mo.at("rpy")[0].get<double>(), mo.at("rpy")[1].get<double>(),
                                   mo.at("rpy")[2].get<double>()));
    std::vector<CgalPoint> hull;
    for (const ssch::Vec3& p : b.shape.points()) {
      hull.emplace_back(p.x(), p.y(), p.z(), 1.0);
    }
    const double radius = b.shape.radius();
    double body_min = std::numeric_limits<double>::infinity();
    double body_max = -std::numeric_limits<double>::infinity();
    std::size_t outside = 0;
    for (const auto& v : mesh.vertices) {
      const Eigen::Vector3d x = pose * toVec(v);
      const ContainmentResult r = exactContainment(x, hull, radius);
      if (!r.inside) {
        ++outside;
      }
      body_min = std::min(body_min, radius - r.distance);
      body_max = std::max(body_max, radius - r.distance);
      ++checked;
    }
    EXPECT_EQ(outside, 0u) << outside << " vertices outside the SSCH";
    std::printf("%-10s %8zu %6zu %10.6f %12.3e %12.3e\n", b.name.c_str(), mesh.vertices.size(),
                b.shape.size(), radius, body_min, body_max);
    min_slack = std::min(min_slack, body_min);
    max_slack = std::max(max_slack, body_max);
  }
  std::printf("%zu vertices checked exactly; slack (radius - distance) from %.3e to %.3e m\n",
              checked, min_slack, max_slack);
  EXPECT_GE(min_slack, 0.0);
}

TEST_F(SampleRobot, MeshesAreClosedAndOutwardOriented) {
  std::set<std::string> formats;
  std::map<std::string, std::size_t> vertex_count;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(humanoidDir() / "meshes")) {
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const std::string ext = file.extension().string();
    formats.insert(ext);
    if (ext == ".stl") {  // binary STL: 80-byte header, uint32 count, 50 bytes per triangle
      const std::string bytes = readText(file);
      ASSERT_GE(bytes.size(), 84u);
      EXPECT_NE(bytes.compare(0, 5, "solid"), 0) << "a binary STL must not start with 'solid'";
      std::uint32_t count = 0;
      for (int i = 3; i >= 0; --i) {
        count = (count << 8) | static_cast<unsigned char>(bytes[80 + i]);
      }
      EXPECT_EQ(bytes.size(), 84u + 50u * count);
    }
    const Mesh raw = loadMesh(file);
    ASSERT_TRUE(raw.ok) << raw.error;
    const Mesh mesh = welded(raw);
    vertex_count["meshes/" + file.filename().string()] = mesh.vertices.size();
    EXPECT_EQ(mesh.vertices.size(), raw.vertices.size()) << "assimp left duplicate vertices";

    // Every undirected edge is used exactly twice, once in each direction.
    std::map<std::pair<unsigned, unsigned>, int> directed;
    std::size_t degenerate = 0;
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d a = toVec(mesh.vertices[f[0]]);
      const Eigen::Vector3d b = toVec(mesh.vertices[f[1]]);
      const Eigen::Vector3d c = toVec(mesh.vertices[f[2]]);
      if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || (b - a).cross(c - a).norm() <= 0.0) {
        ++degenerate;
      }
      for (int k = 0; k < 3; ++k) {
        ++directed[{f[k], f[(k + 1) % 3]}];
      }
    }
    EXPECT_EQ(degenerate, 0u);
    std::size_t bad = 0;
    for (const auto& [edge, n] : directed) {
      const auto reverse = directed.find({edge.second, edge.first});
      if (n != 1 || reverse == directed.end() || reverse->second != 1) {
        ++bad;
      }
    }
    EXPECT_EQ(bad, 0u) << "edges not used exactly once in each direction";

    // Connected components (pieces); each encloses a positive volume (divergence theorem).
    std::vector<unsigned> root(mesh.vertices.size());
    std::iota(root.begin(), root.end(), 0u);
    const auto find = [&root](unsigned v) {
      while (root[v] != v) {
        v = root[v] = root[root[v]];
      }
      return v;
    };
    for (const auto& f : mesh.faces) {
      root[find(f[1])] = find(f[0]);
      root[find(f[2])] = find(f[0]);
    }
    std::map<unsigned, double> volume;
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d a = toVec(mesh.vertices[f[0]]);
      const Eigen::Vector3d b = toVec(mesh.vertices[f[1]]);
      const Eigen::Vector3d c = toVec(mesh.vertices[f[2]]);
      volume[find(f[0])] += a.dot(b.cross(c)) / 6.0;
    }
    for (const auto& [component, v] : volume) {
      EXPECT_GT(v, 0.0) << "component of vertex " << component;
    }
    std::printf("%-16s %6zu vertices %6zu triangles %zu piece(s)\n",
                file.filename().string().c_str(), mesh.vertices.size(), mesh.faces.size(),
                volume.size());
  }
  EXPECT_TRUE(formats.count(".stl"));
  EXPECT_TRUE(formats.count(".obj"));
  EXPECT_EQ(formats.size(), 2u);

  // CAD-like vertex counts; the model records the count of its source mesh.
  for (const ssch::Body& b : model_->bodies) {
    const std::string source = b.fit.at("source").get<std::string>();
    ASSERT_TRUE(vertex_count.count(source)) << source;
    EXPECT_EQ(b.fit.at("vertices").get<std::size_t>(), vertex_count.at(source)) << b.name;
    EXPECT_GE(vertex_count.at(source), 400u) << b.name;
  }
  for (const char* big : {"base", "torso0", "torso1", "torso2", "torso3", "lArm2", "lArm4", "rArm2",
                          "rArm4", "neck1"}) {
    const auto body = std::find_if(model_->bodies.begin(), model_->bodies.end(),
                                   [big](const ssch::Body& b) { return b.name == big; });
    ASSERT_NE(body, model_->bodies.end()) << big;
    EXPECT_GE(vertex_count.at(body->fit.at("source").get<std::string>()), 2000u) << big;
  }
}

TEST_F(SampleRobot, FolderIsSmall) {
  std::uintmax_t bytes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(humanoidDir())) {
    if (entry.is_regular_file()) {
      bytes += entry.file_size();
    }
  }
  std::printf("data/humanoid: %ju bytes\n", bytes);
  EXPECT_LT(bytes, 3u * 1000u * 1000u);
}

}  // namespace
