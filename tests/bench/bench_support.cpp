// See bench_support.hpp.
#include "bench/bench_support.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "test_random.hpp"

namespace ssch::bench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

double signedVolume(const HullMesh& hull) {
  double six_volume = 0.0;
  for (const auto& t : hull.triangles) {
    six_volume += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

Eigen::Quaterniond randomRotation(test::Random& rng) {
  for (;;) {
    const Eigen::Vector4d q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
                            rng.uniform(-1, 1));
    const double n = q.norm();
    if (n > 1e-3 && n <= 1.0) return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
}

std::vector<Eigen::Vector3d> ellipsoidPoints(test::Random& rng, int count) {
  const Eigen::Vector3d axes(rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0));
  const Eigen::Matrix3d rotation = randomRotation(rng).toRotationMatrix();
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) points.push_back(rotation * axes.cwiseProduct(rng.onSphere()));
  return points;
}

double support(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& u) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& p : points) best = std::max(best, p.dot(u));
  return best;
}

// ---- minimal URDF scan ----------------------------------------------------------------------

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string stripComments(std::string text) {
  for (std::size_t begin; (begin = text.find("<!--")) != std::string::npos;) {
    const std::size_t end = text.find("-->", begin);
    text.erase(begin, end == std::string::npos ? std::string::npos : end + 3 - begin);
  }
  return text;
}

bool isNameEnd(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '>' || c == '/';
}

// Element = its opening tag "<tag ...>" and its whole text up to the matching close (or the
// opening tag alone when self-closing). Elements of the same tag must not nest.
struct Element {
  std::string_view open;
  std::string_view whole;
};

std::vector<Element> elements(std::string_view text, std::string_view tag) {
  std::vector<Element> found;
  // Built by append: GCC 12 gives a false -Wrestrict for "<" + std::string(tag).
  std::string open_token("<");
  open_token.append(tag);
  std::string close_token("</");
  close_token.append(tag).append(">");
  std::size_t pos = 0;
  while ((pos = text.find(open_token, pos)) != std::string_view::npos) {
    const std::size_t after = pos + open_token.size();
    if (after >= text.size() || !isNameEnd(text[after])) {
      pos = after;
      continue;
    }
    const std::size_t open_end = text.find('>', after);
    if (open_end == std::string_view::npos)
      throw std::runtime_error("URDF: unterminated <" + std::string(tag));
    const std::string_view open = text.substr(pos, open_end + 1 - pos);
    std::size_t end = open_end + 1;
    if (text[open_end - 1] != '/') {
      const std::size_t close = text.find(close_token, open_end);
      if (close == std::string_view::npos)
        throw std::runtime_error("URDF: <" + std::string(tag) + "> is not closed");
      end = close + close_token.size();
    }
    found.push_back({open, text.substr(pos, end - pos)});
    pos = end;
  }
  return found;
}

std::optional<std::string> attribute(std::string_view open, std::string_view name) {
  std::size_t pos = 0;
  const std::string token = std::string(name) + "=";
  while ((pos = open.find(token, pos)) != std::string_view::npos) {
    if (pos > 0 && (open[pos - 1] == ' ' || open[pos - 1] == '\t' || open[pos - 1] == '\n' ||
                    open[pos - 1] == '\r')) {
      const std::size_t quote = pos + token.size();
      const char q = open[quote];
      const std::size_t end = open.find(q, quote + 1);
      if ((q == '"' || q == '\'') && end != std::string_view::npos)
        return std::string(open.substr(quote + 1, end - quote - 1));
    }
    pos += token.size();
  }
  return std::nullopt;
}

Eigen::Vector3d triple(const std::optional<std::string>& text, const Eigen::Vector3d& fallback) {
  if (!text) return fallback;
  std::istringstream in(*text);
  Eigen::Vector3d v;
  if (!(in >> v[0] >> v[1] >> v[2])) throw std::runtime_error("URDF: bad triple \"" + *text + "\"");
  return v;
}

// URDF origin: translation xyz, rotation Rz(yaw) Ry(pitch) Rx(roll); identity when absent.
Eigen::Isometry3d originOf(std::string_view whole) {
  const std::vector<Element> origins = elements(whole, "origin");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (origins.empty()) return pose;
  const Eigen::Vector3d xyz = triple(attribute(origins[0].open, "xyz"), Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = triple(attribute(origins[0].open, "rpy"), Eigen::Vector3d::Zero());
  pose.translate(xyz);
  pose.rotate(Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()));
  return pose;
}

std::string requiredAttribute(std::string_view open, std::string_view name) {
  auto value = attribute(open, name);
  if (!value)
    throw std::runtime_error("URDF: missing " + std::string(name) + " in " + std::string(open));
  return *value;
}

std::vector<Eigen::Vector3d> objVertices(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read mesh " + path.string());
  std::vector<Eigen::Vector3d> vertices;
  for (std::string line; std::getline(in, line);) {
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    std::istringstream fields(line.substr(1));
    Eigen::Vector3d v;
    if (!(fields >> v[0] >> v[1] >> v[2]))
      throw std::runtime_error("bad vertex line in " + path.string() + ": " + line);
    vertices.push_back(v);
  }
  return vertices;
}

// CGAL's output order can depend on memory addresses, so it may differ from run to run; GJK's
// iteration count (it starts at vertex 0) and FCL's edge walk depend on it. Renumber the vertices
// in the order of their first occurrence in the input, start each triangle at its smallest index
// (keeping its orientation) and sort the triangles, so a run's inputs are reproducible.
HullMesh canonicalOrder(HullMesh hull, const std::vector<Eigen::Vector3d>& input) {
  std::map<std::array<double, 3>, std::size_t> first;
  for (std::size_t i = 0; i < input.size(); ++i)
    first.emplace(std::array<double, 3>{input[i][0], input[i][1], input[i][2]}, i);
  const std::size_t n = hull.vertices.size();
  std::vector<std::size_t> input_index(n);
  for (std::size_t v = 0; v < n; ++v) {
    const auto it = first.find({hull.vertices[v][0], hull.vertices[v][1], hull.vertices[v][2]});
    if (it == first.end())
      throw std::runtime_error("convexHull: a hull vertex is not an input point");
    input_index[v] = it->second;
  }
  std::vector<int> order(n);
  for (std::size_t v = 0; v < n; ++v) order[v] = static_cast<int>(v);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return input_index[x] < input_index[y]; });
  std::vector<int> renumber(n);
  HullMesh out;
  for (std::size_t k = 0; k < n; ++k) {
    renumber[order[k]] = static_cast<int>(k);
    out.vertices.push_back(hull.vertices[order[k]]);
  }
  for (const auto& t : hull.triangles) {
    std::array<int, 3> r = {renumber[t[0]], renumber[t[1]], renumber[t[2]]};
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
    out.triangles.push_back(r);
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  return out;
}

}  // namespace

HullMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Point> input;
  input.reserve(points.size());
  for (const auto& p : points) input.emplace_back(p[0], p[1], p[2]);
  Mesh mesh;
  CGAL::convex_hull_3(input.begin(), input.end(), mesh);
  HullMesh hull;
  // A freshly built Surface_mesh has no removed elements: vertex indices are 0 .. n-1.
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    if (static_cast<std::size_t>(v) != hull.vertices.size())
      throw std::runtime_error("convexHull: unexpected vertex numbering");
    hull.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (Mesh::Face_index f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k == 3) throw std::runtime_error("convexHull: non-triangular face");
      t[k++] = static_cast<int>(static_cast<std::size_t>(v));
    }
    if (k != 3) throw std::runtime_error("convexHull: degenerate face");
    hull.triangles.push_back(t);
  }
  // A closed triangulated polytope has 2 V - 4 triangles and positive volume.
  if (hull.vertices.size() < 4 || hull.triangles.size() != 2 * hull.vertices.size() - 4 ||
      !(signedVolume(hull) > 0.0)) {
    throw std::runtime_error("convexHull: the points do not span a volume");
  }
  return canonicalOrder(std::move(hull), points);
}

std::shared_ptr<const fcl::Convexd> fclConvex(const HullMesh& hull) {
  auto vertices =
      std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * hull.triangles.size());
  for (const auto& t : hull.triangles) {
    faces->push_back(3);
    faces->insert(faces->end(), t.begin(), t.end());
  }
  auto convex = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()),
                                               faces, /*throw_if_invalid=*/true);
  convex->computeLocalAABB();
  return convex;
}

HullPair randomSeparatedPair(int count, double gap, std::uint64_t seed) {
  test::Random rng(seed);
  HullPair pair;
  for (;;) {
    const std::vector<Eigen::Vector3d> points = ellipsoidPoints(rng, count);
    pair.a = convexHull(points);
    if (static_cast<int>(pair.a.vertices.size()) == count) break;
  }
  for (;;) {
    std::vector<Eigen::Vector3d> points = ellipsoidPoints(rng, count);
    const Eigen::Vector3d u = rng.onSphere();
    const double shift = support(pair.a.vertices, u) + support(points, -u) + gap;
    for (auto& p : points) p += shift * u;
    pair.b = convexHull(points);
    if (static_cast<int>(pair.b.vertices.size()) == count) break;
  }
  return pair;
}

std::vector<RobotBody> loadRobotAtZero(const std::filesystem::path& urdf) {
  const std::string text = stripComments(readFile(urdf));

  struct JointInfo {
    std::string parent;
    Eigen::Isometry3d origin;
  };
  std::map<std::string, JointInfo> joint_of_child;
  for (const Element& joint : elements(text, "joint")) {
    const auto parents = elements(joint.whole, "parent");
    const auto children = elements(joint.whole, "child");
    if (parents.empty() || children.empty())
      throw std::runtime_error("URDF: joint without parent or child: " + std::string(joint.open));
    joint_of_child[requiredAttribute(children[0].open, "link")] = {
        requiredAttribute(parents[0].open, "link"), originOf(joint.whole)};
  }

  // Zero configuration: every joint's motion is the identity, so a link's pose is the product
  // of the joint origins on its path from the root.
  auto linkPose = [&](const std::string& link) {
    std::vector<const JointInfo*> chain;
    std::string current = link;
    for (auto it = joint_of_child.find(current); it != joint_of_child.end();
         it = joint_of_child.find(current)) {
      chain.push_back(&it->second);
      current = it->second.parent;
      if (chain.size() > joint_of_child.size())
        throw std::runtime_error("URDF: the joints form a cycle");
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) pose = pose * (*it)->origin;
    return pose;
  };

  std::vector<RobotBody> bodies;
  for (const Element& link : elements(text, "link")) {
    const std::string name = requiredAttribute(link.open, "name");
    for (const Element& collision : elements(link.whole, "collision")) {
      const auto meshes = elements(collision.whole, "mesh");
      if (meshes.empty())
        continue;  // primitives (box, cylinder, ...) are not meshes; not benchmarked
      const std::filesystem::path file =
          urdf.parent_path() / requiredAttribute(meshes[0].open, "filename");
      const Eigen::Vector3d scale = triple(attribute(meshes[0].open, "scale"), {1.0, 1.0, 1.0});
      const Eigen::Isometry3d pose = linkPose(name) * originOf(collision.whole);
      std::vector<Eigen::Vector3d> points = objVertices(file);
      for (auto& p : points) p = pose * scale.cwiseProduct(p);
      bodies.push_back({name, convexHull(points)});
    }
  }
  return bodies;
}

}  // namespace ssch::bench
