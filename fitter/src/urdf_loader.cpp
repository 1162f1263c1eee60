#include "ssch/fit/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <set>
#include <sstream>
#include <system_error>

#include "ssch/fit/hull_points.hpp"
#include "ssch/input_file.hpp"
#include "ssch/utf8.hpp"

namespace ssch::fit {
namespace {

/// Larger URDF files are refused as hostile input.
constexpr std::uintmax_t kMaxUrdfBytes = 256u << 20;

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// Keeps urdfdom's messages (it reports through console_bridge) off the terminal while it
/// parses, and keeps its errors for our one-line message.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!errors_.empty()) errors_ += "; ";
    errors_ += text;
  }
  /// urdfdom's errors, innermost first (it adds the link or joint on the way out).
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string readText(const std::filesystem::path& file, const std::string& source) {
  std::string text = readInputFile(file, kMaxUrdfBytes);
  if (text.empty()) throw InputError(source + ": the file is empty");
  return text;
}

/// The 1-based line of the first byte that is not part of well-formed UTF-8, or 0 if there is
/// none. XML without an encoding declaration is UTF-8, and the model JSON that ssch-fit writes
/// must be: a name or path with such a byte would fail only at the very end, after the fit.
std::size_t badUtf8Line(const std::string& text) {
  const std::size_t at = firstInvalidUtf8(text);
  if (at == std::string_view::npos) return 0;
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
}

/// TinyXML, which both urdfdom and readOutline use, parses nested elements by recursion: 100,000
/// levels overflow the stack (measured: SIGSEGV; 20,000 pass). No URDF nests more than a handful.
constexpr int kMaxXmlDepth = 1000;

/// The 1-based line where the element nesting of `text` first passes kMaxXmlDepth, or 0. A scan
/// of the markup, not a parser: comments, CDATA, processing instructions and declarations are
/// skipped, and quoted attribute values may hold '>'. On malformed XML it may count differently
/// from TinyXML, which then reports the XML error itself.
std::size_t tooDeepLine(const std::string& text) {
  int depth = 0;
  std::size_t line = 1;
  auto skipPast = [&](std::size_t from, const char* end) {
    const std::size_t at = text.find(end, from);
    const std::size_t stop = at == std::string::npos ? text.size() : at + std::strlen(end);
    line += static_cast<std::size_t>(std::count(text.begin() + from, text.begin() + stop, '\n'));
    return stop;
  };
  for (std::size_t k = 0; k < text.size();) {
    if (text[k] == '\n') ++line;
    if (text[k] != '<') {
      ++k;
      continue;
    }
    if (text.compare(k, 4, "<!--") == 0) {
      k = skipPast(k, "-->");
    } else if (text.compare(k, 9, "<![CDATA[") == 0) {
      k = skipPast(k, "]]>");
    } else if (text.compare(k, 2, "<?") == 0) {
      k = skipPast(k, "?>");
    } else if (text.compare(k, 2, "<!") == 0 || text.compare(k, 2, "</") == 0) {
      if (text[k + 1] == '/') --depth;
      k = skipPast(k, ">");
    } else {  // a start tag: find its end outside quoted values
      char quote = 0;
      std::size_t end = k + 1;
      for (; end < text.size() && (quote != 0 || text[end] != '>'); ++end) {
        if (text[end] == '\n') ++line;
        if (quote == 0 && (text[end] == '"' || text[end] == '\'')) {
          quote = text[end];
        } else if (text[end] == quote) {
          quote = 0;
        }
      }
      if (end >= text.size() || text[end - 1] != '/') ++depth;
      if (depth > kMaxXmlDepth) return line;
      k = end + 1;
    }
  }
  return 0;
}

/// What the loader reads from the XML itself: link and joint names in document order (urdfdom's
/// maps are sorted by name), each link's count of collision and visual elements, and each joint's
/// parent and child link.
struct Outline {
  struct Link {
    std::string name;
    std::size_t collisions = 0;
    std::size_t visuals = 0;
  };
  struct Joint {
    std::string name, parent, child;
  };
  std::vector<Link> links;
  std::vector<Joint> joints;
};

std::size_t childCount(const TiXmlElement& element, const char* tag) {
  std::size_t count = 0;
  for (const TiXmlElement* e = element.FirstChildElement(tag); e != nullptr;
       e = e->NextSiblingElement(tag)) {
    ++count;
  }
  return count;
}

std::string childLink(const TiXmlElement& joint, const char* tag) {
  const TiXmlElement* element = joint.FirstChildElement(tag);
  const char* link = element == nullptr ? nullptr : element->Attribute("link");
  return link == nullptr ? std::string() : std::string(link);
}

/// Refuses an element of `parent` that appears twice where urdfdom reads only the first and
/// silently drops the rest: a second <geometry> or <origin> was geometry or a pose the body did
/// not get. `what` names the parent ("link 'a' collision").
void refuseRepeated(const TiXmlElement& parent, std::initializer_list<const char*> tags,
                    const std::string& what, const std::string& source) {
  for (const char* tag : tags) {
    const TiXmlElement* first = parent.FirstChildElement(tag);
    const TiXmlElement* second = first == nullptr ? nullptr : first->NextSiblingElement(tag);
    if (second == nullptr) continue;
    throw InputError(source + ": line " + std::to_string(second->Row()) + ": " + what +
                     " has a second <" + tag + "> (urdfdom reads only the first)");
  }
}

/// Malformed XML gives an empty outline; urdfdom then says what is wrong with it. A link or joint
/// named "" is refused here (InputError naming `source` and the line): urdfdom accepts it, and the
/// model cannot name such a frame or joint.
Outline readOutline(const std::string& text, const std::string& source) {
  Outline outline;
  TiXmlDocument document;
  document.Parse(text.c_str());
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return outline;
  if (const TiXmlElement* again = robot->NextSiblingElement("robot"); again != nullptr) {
    throw InputError(source + ": line " + std::to_string(again->Row()) +
                     ": a second <robot> (urdfdom reads only the first)");
  }
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    const std::string tag = e->Value();
    if (*name == '\0' && (tag == "link" || tag == "joint")) {
      throw InputError(source + ": line " + std::to_string(e->Row()) + ": a " + tag +
                       " with an empty name");
    }
    if (tag == "link") {
      outline.links.push_back({name, childCount(*e, "collision"), childCount(*e, "visual")});
      for (const char* kind : {"collision", "visual"}) {
        for (const TiXmlElement* g = e->FirstChildElement(kind); g != nullptr;
             g = g->NextSiblingElement(kind)) {
          refuseRepeated(*g, {"geometry", "origin"}, "link '" + std::string(name) + "' " + kind,
                         source);
          if (const TiXmlElement* geometry = g->FirstChildElement("geometry")) {
            if (const TiXmlElement* shape = geometry->FirstChildElement();
                shape != nullptr && shape->NextSiblingElement() != nullptr) {
              throw InputError(source + ": line " +
                               std::to_string(shape->NextSiblingElement()->Row()) + ": link '" +
                               name + "' " + kind +
                               ": a <geometry> holds one shape (urdfdom reads only the first)");
            }
          }
        }
      }
    }
    if (tag == "joint") {
      refuseRepeated(*e, {"origin", "axis", "limit", "parent", "child", "mimic"},
                     "joint '" + std::string(name) + "'", source);
      outline.joints.push_back({name, childLink(*e, "parent"), childLink(*e, "child")});
    }
  }
  return outline;
}

/// Refuses a link with two parent joints and a cycle of joints before urdfdom parses: urdfdom 3
/// accepts the first (the frame walk would then never end) and, on the second, gives up with the
/// cycle's links owning each other, so it leaks them. Linear in the number of links: each walk
/// towards the root stops at a link an earlier walk has cleared.
void checkJointTree(const Outline& outline, const std::string& source) {
  std::map<std::string, const Outline::Joint*> parent_joint;
  for (const Outline::Joint& joint : outline.joints) {
    if (joint.child.empty()) continue;  // urdfdom names the joint
    const auto [at, added] = parent_joint.emplace(joint.child, &joint);
    if (!added) {
      throw InputError(source + ": link '" + joint.child + "' is the child of joints '" +
                       at->second->name + "' and '" + joint.name + "' (a cycle, or two parents)");
    }
  }
  std::map<std::string, std::size_t> walk_of;  // the walk that first reached a link
  for (std::size_t walk = 0; walk < outline.links.size(); ++walk) {
    std::string link = outline.links[walk].name;
    while (true) {
      const auto [at, added] = walk_of.emplace(link, walk);
      if (!added) {
        if (at->second != walk) break;  // cleared by an earlier walk
        throw InputError(source + ": the joints form a cycle through link '" + link +
                         "' (no root link)");
      }
      const auto up = parent_joint.find(link);
      if (up == parent_joint.end()) break;  // a root, or a parent urdfdom will report
      link = up->second->parent;
    }
  }
}

Pose toPose(const urdf::Pose& pose, const std::string& where) {
  const Vec3 t(pose.position.x, pose.position.y, pose.position.z);
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (!t.allFinite() || !q.coeffs().allFinite()) {
    throw InputError(where + ": the origin is not finite");
  }
  // As for vertices (hull_points.hpp): not a robot in metres, and the frames' bounds would
  // overflow in the checker.
  if (t.cwiseAbs().maxCoeff() > kMaxCoordinate) {
    throw InputError(where + ": the origin is beyond 1e9 m (wrong unit?)");
  }
  Pose out = Pose::Identity();
  out.translation() = t;
  out.linear() = q.normalized().toRotationMatrix();
  return out;
}

bool isSchemeFree(const std::string& path) {
  return path.find("://") == std::string::npos;
}

/// The non-empty entries of the ':'-separated environment variable `variable`.
std::vector<std::filesystem::path> pathList(const char* variable) {
  std::vector<std::filesystem::path> list;
  if (const char* value = std::getenv(variable); value != nullptr) {
    std::stringstream entries(value);
    for (std::string entry; std::getline(entries, entry, ':');) {
      if (!entry.empty()) list.emplace_back(entry);
    }
  }
  return list;
}

/// The package's folder, or empty when it cannot be found.
std::filesystem::path findPackage(const std::string& name, const std::filesystem::path& urdf_dir,
                                  const PackagePaths& packages) {
  if (auto it = packages.find(name); it != packages.end()) return it->second;
  std::error_code error;
  for (const std::filesystem::path& dir : pathList("ROS_PACKAGE_PATH")) {  // ROS 1
    if (std::filesystem::is_directory(dir / name, error)) return dir / name;
    if (dir.filename() == name && std::filesystem::is_directory(dir, error)) return dir;
  }
  for (const std::filesystem::path& prefix : pathList("AMENT_PREFIX_PATH")) {  // ROS 2
    if (std::filesystem::is_directory(prefix / "share" / name, error))
      return prefix / "share" / name;
  }
  for (std::filesystem::path dir = std::filesystem::absolute(urdf_dir, error); !dir.empty();
       dir = dir.parent_path()) {
    if (dir.filename() == name) return dir;
    if (dir == dir.parent_path()) break;
  }
  return {};
}

/// Resolves a mesh filename; on failure returns empty and sets `problem`.
std::filesystem::path resolveMesh(const std::string& filename,
                                  const std::filesystem::path& urdf_dir,
                                  const PackagePaths& packages, std::string& problem) {
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";
  if (filename.empty()) {  // would resolve to the URDF's folder, or to nothing
    problem = "the filename is empty";
    return {};
  }
  if (filename.rfind(kPackage, 0) == 0) {
    const std::string rest = filename.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos) {
      problem = "malformed package path";
      return {};
    }
    const std::filesystem::path dir = findPackage(name, urdf_dir, packages);
    if (dir.empty()) {
      problem = "package '" + name + "' not found (give --package-path " + name + "=DIR)";
      return {};
    }
    return dir / rest.substr(slash + 1);
  }
  if (filename.rfind(kFile, 0) == 0) return std::filesystem::path(filename.substr(kFile.size()));
  if (!isSchemeFree(filename)) {
    problem = "unsupported URI scheme";
    return {};
  }
  const std::filesystem::path path(filename);
  return path.is_absolute() ? path : urdf_dir / path;
}

UrdfGeometry toGeometry(const urdf::Geometry* geometry, const urdf::Pose& origin,
                        const std::string& name, const std::string& where,
                        const std::filesystem::path& urdf_dir, const PackagePaths& packages) {
  if (geometry == nullptr) throw InputError(where + ": no geometry");
  UrdfGeometry out;
  out.origin = toPose(origin, where);
  out.name = name;
  auto positive = [&](double value, const std::string& what) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw InputError(where + ": " + what + " must be positive and finite, got " + number(value));
    }
    return value;
  };
  switch (geometry->type) {
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      out.kind = UrdfGeometry::Kind::kMesh;
      out.filename = mesh.filename;
      out.scale = Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      if (!out.scale.allFinite() || out.scale.minCoeff() <= 0.0) {
        throw InputError(where + ": mesh '" + mesh.filename +
                         "': the scale must be positive and finite");
      }
      std::string problem;
      out.file = resolveMesh(mesh.filename, urdf_dir, packages, problem);
      if (out.file.empty()) out.problem = where + ": mesh '" + mesh.filename + "': " + problem;
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      out.kind = UrdfGeometry::Kind::kBox;
      out.size = Vec3(positive(box.dim.x, "the box size"), positive(box.dim.y, "the box size"),
                      positive(box.dim.z, "the box size"));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      out.kind = UrdfGeometry::Kind::kCylinder;
      out.radius = positive(cylinder.radius, "the cylinder radius");
      out.length = positive(cylinder.length, "the cylinder length");
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
      out.kind = UrdfGeometry::Kind::kSphere;
      out.radius = positive(sphere.radius, "the sphere radius");
      break;
    }
  }
  return out;
}

template <class Element>
std::vector<UrdfGeometry> toGeometries(const std::vector<std::shared_ptr<Element>>& elements,
                                       const std::string& where, const std::string& kind,
                                       const std::filesystem::path& urdf_dir,
                                       const PackagePaths& packages) {
  std::vector<UrdfGeometry> out;
  for (std::size_t k = 0; k < elements.size(); ++k) {
    if (!elements[k]) continue;
    const std::string at = where + " " + kind + " " + std::to_string(k);
    out.push_back(toGeometry(elements[k]->geometry.get(), elements[k]->origin, elements[k]->name,
                             at, urdf_dir, packages));
  }
  return out;
}

std::string jointType(const urdf::Joint& joint, const std::string& where) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::FLOATING:
      throw InputError(where +
                       ": floating joints are not supported (the model is one tree of "
                       "revolute, continuous, prismatic and fixed joints)");
    case urdf::Joint::PLANAR:
      throw InputError(where +
                       ": planar joints are not supported (the model is one tree of "
                       "revolute, continuous, prismatic and fixed joints)");
    default:
      throw InputError(where + ": unknown joint type");
  }
}

UrdfJoint toJoint(const urdf::Joint& joint, const std::string& source) {
  const std::string where = source + ": joint '" + joint.name + "'";
  UrdfJoint out;
  out.name = joint.name;
  out.type = jointType(joint, where);
  out.parent = joint.parent_link_name;
  out.child = joint.child_link_name;
  out.origin = toPose(joint.parent_to_joint_origin_transform, where);
  if (out.type == "fixed") return out;
  const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!axis.allFinite()) throw InputError(where + ": the axis is not finite");
  if (axis.norm() < 1e-9) throw InputError(where + ": the axis is zero");
  // Scaled to its largest component first: the norm of "1e200 0 0" overflows to inf, and the
  // axis, a direction, would normalise to zero.
  out.axis = (axis / axis.cwiseAbs().maxCoeff()).normalized();
  if (joint.limits) {
    const urdf::JointLimits& limits = *joint.limits;
    if (out.type != "continuous") {
      if (!std::isfinite(limits.lower) || !std::isfinite(limits.upper)) {
        throw InputError(where + ": the limits are not finite");
      }
      if (limits.lower > limits.upper) {
        throw InputError(where + ": lower limit " + number(limits.lower) + " above upper limit " +
                         number(limits.upper));
      }
      out.lower = limits.lower;
      out.upper = limits.upper;
    }
    if (std::isnan(limits.velocity) || limits.velocity < 0.0 || std::isinf(limits.velocity)) {
      throw InputError(where + ": the velocity limit must be >= 0 and finite, got " +
                       number(limits.velocity));
    }
    if (limits.velocity > 0.0) out.velocity = limits.velocity;
  } else if (out.type != "continuous") {
    throw InputError(where + ": no <limit>");
  }
  return out;
}

/// Resolves mimic chains to independent masters; refuses unknown masters, fixed masters and
/// cycles.
void resolveMimics(const urdf::ModelInterface& model, std::vector<UrdfJoint>& joints,
                   const std::string& source) {
  std::map<std::string, const UrdfJoint*> by_name;
  for (const UrdfJoint& joint : joints) by_name[joint.name] = &joint;
  std::vector<std::optional<Mimic>> resolved(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    Mimic mimic;  // q_i = multiplier * q_master + offset
    mimic.joint = joints[i].name;
    std::set<std::string> seen = {joints[i].name};
    for (;;) {
      const urdf::JointConstSharedPtr at = model.getJoint(mimic.joint);
      if (!at || !at->mimic) break;
      const std::string where = source + ": joint '" + at->name + "'";
      const urdf::JointMimic& m = *at->mimic;
      if (!std::isfinite(m.multiplier) || !std::isfinite(m.offset)) {
        throw InputError(where + ": the mimic multiplier and offset must be finite");
      }
      const auto master = by_name.find(m.joint_name);
      if (master == by_name.end()) {
        throw InputError(where + ": mimics unknown joint '" + m.joint_name + "'");
      }
      if (master->second->type == "fixed") {
        throw InputError(where + ": mimics fixed joint '" + m.joint_name + "'");
      }
      if (!seen.insert(m.joint_name).second) {
        throw InputError(source + ": joint '" + joints[i].name + "': mimic cycle through '" +
                         m.joint_name + "'");
      }
      // q_at = m.multiplier * q_next + m.offset, composed into q_i.
      mimic.offset += mimic.multiplier * m.offset;
      mimic.multiplier *= m.multiplier;
      mimic.joint = m.joint_name;
    }
    if (mimic.joint != joints[i].name) resolved[i] = mimic;
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (resolved[i] && joints[i].type == "fixed") continue;  // a fixed joint does not move
    joints[i].mimic = resolved[i];
  }
}

}  // namespace

std::string UrdfGeometry::describe() const {
  switch (kind) {
    case Kind::kMesh:
      return filename;
    case Kind::kBox:
      return "box " + number(size.x()) + " x " + number(size.y()) + " x " + number(size.z());
    case Kind::kCylinder:
      return "cylinder r " + number(radius) + " l " + number(length);
    case Kind::kSphere:
      return "sphere r " + number(radius);
  }
  return {};
}

std::pair<std::string, std::filesystem::path> parsePackagePath(const std::string& entry) {
  const std::size_t eq = entry.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size()) {
    throw InputError("--package-path '" + entry + "': expected NAME=DIR");
  }
  return {entry.substr(0, eq), std::filesystem::path(entry.substr(eq + 1))};
}

/// Throws if urdfdom kept fewer than the `in_file` `kind` elements of a link: `parsed` in its
/// array, or the single `has_one` (urdfdom versions that fill only that).
void checkAllParsed(std::size_t parsed, bool has_one, std::size_t in_file, const std::string& where,
                    const char* kind, const std::string& errors) {
  const std::size_t kept = std::max(parsed, has_one ? std::size_t{1} : std::size_t{0});
  if (kept >= in_file) return;
  throw InputError(where + ": urdfdom could not read " + std::to_string(in_file - kept) +
                   " of its " + std::to_string(in_file) + " " + kind + " elements" +
                   (errors.empty() ? std::string() : " (" + oneLine(errors) + ")"));
}

UrdfRobot loadUrdf(const std::filesystem::path& file, const PackagePaths& packages) {
  const std::string source = file.string();
  const std::string text = readText(file, source);
  if (const std::size_t line = badUtf8Line(text); line != 0) {
    throw InputError(source + ": line " + std::to_string(line) + ": not valid UTF-8");
  }
  if (const std::size_t line = tooDeepLine(text); line != 0) {
    throw InputError(source + ": line " + std::to_string(line) + ": elements nested deeper than " +
                     std::to_string(kMaxXmlDepth) + " levels");
  }
  const Outline outline = readOutline(text, source);
  checkJointTree(outline, source);
  urdf::ModelInterfaceSharedPtr model;
  std::string parse_errors;  // urdfdom logs an element it cannot parse and may drop it (below)
  {
    const CapturedLog log;
    try {
      model = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      throw InputError(source + ": not a valid URDF: " + oneLine(e.what()));
    }
    if (!model) {
      const std::string why = log.errors().empty() ? "urdfdom rejected it" : log.errors();
      throw InputError(source + ": not a valid URDF: " + oneLine(why));
    }
    parse_errors = log.errors();
  }
  if (!model->getRoot()) throw InputError(source + ": not a valid URDF: no root link");

  UrdfRobot robot;
  robot.name = model->getName();
  robot.source = source;
  robot.root = model->getRoot()->name;
  const std::filesystem::path dir = file.parent_path();

  for (const Outline::Link& entry : outline.links) {
    const std::string& name = entry.name;
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link) continue;
    const std::string where = source + ": link '" + name + "'";
    // urdfdom 3 drops a collision or visual element it cannot parse (a box size "nan 1 1", a
    // scale of two numbers) and still returns the model. The body would then miss that geometry,
    // so a dropped element is an error.
    checkAllParsed(link->collision_array.size(), link->collision != nullptr, entry.collisions,
                   where, "collision", parse_errors);
    checkAllParsed(link->visual_array.size(), link->visual != nullptr, entry.visuals, where,
                   "visual", parse_errors);
    UrdfLink out;
    out.name = name;
    out.collision = toGeometries(link->collision_array, where, "collision", dir, packages);
    if (out.collision.empty() && link->collision) {
      out.collision = toGeometries(std::vector{link->collision}, where, "collision", dir, packages);
    }
    out.visual = toGeometries(link->visual_array, where, "visual", dir, packages);
    if (out.visual.empty() && link->visual) {
      out.visual = toGeometries(std::vector{link->visual}, where, "visual", dir, packages);
    }
    robot.links.push_back(std::move(out));
  }
  for (const Outline::Joint& entry : outline.joints) {
    const urdf::JointConstSharedPtr joint = model->getJoint(entry.name);
    if (joint) robot.joints.push_back(toJoint(*joint, source));
  }
  if (robot.links.size() != model->links_.size() || robot.joints.size() != model->joints_.size()) {
    throw InputError(source + ": duplicate link or joint names");
  }
  resolveMimics(*model, robot.joints, source);
  return robot;
}

}  // namespace ssch::fit
