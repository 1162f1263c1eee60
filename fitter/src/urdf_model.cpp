#include "ssch/fit/urdf_model.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "ssch/fit/ignore_pairs.hpp"
#include "ssch/utf8.hpp"

namespace ssch::fit {
namespace {

/// Where each link ended up: its model frame and the link frame's pose in it.
struct LinkPlace {
  std::string frame;
  Pose pose = Pose::Identity();
  int fixed_joints = 0;  ///< how many fixed joint origins `pose` composes
  double reach = 0.0;    ///< the sum of their translations' lengths
};

/// How far `transforms` rigid transforms (or scales) applied in double, one after the other, may
/// move a point from where the exact transforms of the URDF's numbers put it, when the point and
/// the translations are at most `lengths` long in all: the rotation from rpy (a few ulps of its
/// sines and cosines), the product and the translation each cost a few 2^-53 of those lengths;
/// 2^-48 = 32 x 2^-53 a transform leaves room for all of them.
double transformRounding(int transforms, double lengths) {
  // No transform is exact, even for lengths that overflowed (0 x inf is NaN).
  return transforms == 0 ? 0.0 : 0x1p-48 * transforms * lengths;
}

/// The largest |v| of `vertices`.
double largestNorm(const std::vector<Vec3>& vertices) {
  double largest = 0.0;
  for (const Vec3& v : vertices) largest = std::max(largest, v.norm());
  return largest;
}

nlohmann::json originJson(const Origin& origin) {
  return {{"xyz", {origin.xyz.x(), origin.xyz.y(), origin.xyz.z()}},
          {"rpy", {origin.rpy.x(), origin.rpy.y(), origin.rpy.z()}}};
}

JointType modelJointType(const std::string& type) {
  if (type == "continuous") return JointType::kContinuous;
  if (type == "prismatic") return JointType::kPrismatic;
  return JointType::kRevolute;
}

/// Walks the tree from the root (joints in file order) and builds the frames.
std::map<std::string, LinkPlace> buildFrames(const UrdfRobot& robot, const RobotOptions& options,
                                             Model& model) {
  std::map<std::string, std::vector<const UrdfJoint*>> children;
  for (const UrdfJoint& joint : robot.joints) children[joint.parent].push_back(&joint);
  std::map<std::string, LinkPlace> place;
  place[robot.root] = {robot.root, Pose::Identity()};
  std::vector<std::string> pending = {robot.root};
  std::map<std::string, Frame> frames;
  while (!pending.empty()) {
    const std::string link = pending.back();
    pending.pop_back();
    for (const UrdfJoint* joint : children[link]) {
      const LinkPlace& parent = place.at(link);
      const Pose pose = parent.pose * joint->origin;
      if (joint->type == "fixed") {
        place[joint->child] = {parent.frame, pose, parent.fixed_joints + 1,
                               parent.reach + joint->origin.translation().norm()};
      } else {
        place[joint->child] = {joint->child, Pose::Identity(), 0, 0.0};
        Frame frame;
        frame.name = joint->child;
        frame.parent = parent.frame;
        frame.origin = toOrigin(pose);
        Joint j;
        j.name = joint->name;
        j.type = modelJointType(joint->type);
        j.axis = joint->axis;
        j.lower = joint->lower;
        j.upper = joint->upper;
        j.velocity = joint->velocity.value_or(0.0);
        j.acceleration = options.acceleration;
        j.deceleration = options.deceleration;
        j.mimic = joint->mimic;
        frame.joint = j;
        frames[joint->name] = frame;
      }
      pending.push_back(joint->child);
    }
  }
  Frame root;
  root.name = robot.root;
  model.frames.push_back(root);
  for (const UrdfJoint& joint : robot.joints) {
    if (auto it = frames.find(joint.name); it != frames.end()) model.frames.push_back(it->second);
  }
  return place;
}

/// The geometry a link is fitted with: its collision elements or, when it has none and
/// RobotOptions::use_visual is set, its visual ones.
struct LinkGeometry {
  const std::vector<UrdfGeometry>& elements;
  bool visual = false;
};

LinkGeometry fittedGeometry(const UrdfLink& link, const RobotOptions& options) {
  const bool visual = link.collision.empty() && options.use_visual && !link.visual.empty();
  return {visual ? link.visual : link.collision, visual};
}

std::string meshKey(const UrdfGeometry& element) {
  return element.file.lexically_normal().string();
}

/// Vertices of one element in its link's frame.
class ElementVertices {
 public:
  /// Reads every mesh file the robot's fitted geometry names, LoadOptions::parallel_reads at a
  /// time. A file's warning or error is reported where the serial walk over the links first
  /// needs the file, so the messages come in the order of the URDF.
  ElementVertices(const UrdfRobot& robot, const RobotOptions& options,
                  std::vector<std::string>& warnings)
      : options_(options), warnings_(warnings) {
    std::vector<std::filesystem::path> files;
    std::vector<std::string> keys;
    for (const UrdfLink& link : robot.links) {
      for (const UrdfGeometry& element : fittedGeometry(link, options).elements) {
        if (element.kind != UrdfGeometry::Kind::kMesh || !element.problem.empty()) continue;
        std::string key = meshKey(element);
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
        keys.push_back(std::move(key));
        files.push_back(element.file);
      }
    }
    std::vector<MeshRead> reads = loadMeshes(files, options.load);
    for (std::size_t k = 0; k < keys.size(); ++k) reads_.emplace(keys[k], std::move(reads[k]));
  }

  /// Pieces of the element (one unless a mesh is split per node or mesh), in the link frame.
  std::vector<MeshPiece> pieces(const UrdfGeometry& element, const std::string& where,
                                const std::string& base) {
    std::vector<MeshPiece> out;
    switch (element.kind) {
      case UrdfGeometry::Kind::kMesh:
        out = splitMesh(mesh(element, where), options_.split, base);
        break;
      case UrdfGeometry::Kind::kBox:
        out.push_back({base, boxVertices(element.size)});
        break;
      case UrdfGeometry::Kind::kCylinder:
        out.push_back(
            {base, cylinderVertices(element.radius, element.length, options_.primitive_tolerance)});
        break;
      case UrdfGeometry::Kind::kSphere:
        out.push_back({base, sphereVertices(element.radius, options_.primitive_tolerance)});
        break;
    }
    // The reader's rounding grows with the scale (the rotation keeps lengths, to 2^-52); then
    // the scale and the origin round (BodyInput::rounding).
    const Eigen::DiagonalMatrix<double, 3> scale(element.scale);
    for (MeshPiece& piece : out) {
      for (Vec3& v : piece.vertices) v = scale * v;
      const double lengths = largestNorm(piece.vertices) + element.origin.translation().norm();
      piece.rounding = (1.0 + 0x1p-40) * element.scale.maxCoeff() * piece.rounding +
                       transformRounding(2, lengths);
      for (Vec3& v : piece.vertices) v = element.origin * v;
    }
    if (out.size() == 1) out.front().name = base;
    return out;
  }

 private:
  const LoadedMesh& mesh(const UrdfGeometry& element, const std::string& where) {
    if (!element.problem.empty()) throw InputError(element.problem);
    const std::string key = meshKey(element);
    const MeshRead& read = reads_.at(key);  // every mesh element's file was read up front
    try {
      if (read.error) std::rethrow_exception(read.error);
    } catch (const InputError& e) {
      throw InputError(where + ": mesh '" + element.filename + "': " + e.what());
    }
    if (warned_.insert(key).second) {
      if (std::string warning = ignoredPrimitivesWarning(read.mesh); !warning.empty()) {
        warnings_.push_back(where + ": " + warning);
      }
    }
    return read.mesh;
  }

  const RobotOptions& options_;
  std::vector<std::string>& warnings_;
  std::map<std::string, MeshRead> reads_;  ///< by meshKey
  std::set<std::string> warned_;           ///< keys whose warning has been given
};

/// One line for every link without geometry: a robot has many frames-only links (mounts, camera
/// frames, tool points), and a line each buried the other warnings. The first few are named.
std::string skippedLinksWarning(const std::string& source, const std::vector<std::string>& links,
                                bool use_visual) {
  constexpr std::size_t kNamed = 8;
  std::string names;
  for (std::size_t k = 0; k < std::min(links.size(), kNamed); ++k) {
    names += (k > 0 ? ", '" : "'") + excerpt(links[k]) + "'";
  }
  if (links.size() > kNamed) names += " and " + std::to_string(links.size() - kNamed) + " more";
  const std::string what =
      use_visual ? "neither collision nor visual geometry" : "no collision geometry";
  const std::string hint = use_visual ? "" : " (--use-visual uses visual geometry)";
  if (links.size() == 1) return source + ": link " + names + ": " + what + ", skipped" + hint;
  return source + ": " + std::to_string(links.size()) + " links have " + what + ", skipped" + hint +
         ": " + names;
}

}  // namespace

Origin toOrigin(const Pose& pose) {
  // R = Rz(yaw) Ry(pitch) Rx(roll) (kinematics.hpp). Reading roll and pitch straight off R
  // divides by cos(pitch) and loses all precision near pitch = +-90 deg, so yaw is taken first
  // and the rest from N = Rz(-yaw) R = Ry(pitch) Rx(roll), whose entries give pitch and roll
  // without that factor. Near gimbal lock yaw is ill-determined, but any error in it is taken up
  // by roll (Rz(d) Ry(+-90) = Ry(+-90) Rx(-+d)), so R is still reproduced to rounding.
  const Eigen::Matrix3d r = pose.linear();
  Origin origin;
  origin.xyz = pose.translation();
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const Eigen::Matrix3d n = Eigen::AngleAxisd(-yaw, Vec3::UnitZ()).toRotationMatrix() * r;
  origin.rpy = Vec3(std::atan2(-n(1, 2), n(1, 1)), std::atan2(-n(2, 0), n(0, 0)), yaw);
  origin.rpy = origin.rpy.array() + 0.0;  // -0 -> +0: the model file shows no "-0.0"
  return origin;
}

RobotInput robotInput(const UrdfRobot& robot, const RobotOptions& options) {
  RobotInput out;
  out.model.name = robot.name.empty() ? std::string("robot") : robot.name;
  const std::map<std::string, LinkPlace> place = buildFrames(robot, options, out.model);
  ElementVertices vertices(robot, options, out.warnings);
  std::vector<std::string> skipped;  // links without geometry, reported in one line
  for (const UrdfLink& link : robot.links) {
    const std::string where = robot.source + ": link '" + link.name + "'";
    const auto [elements, visual] = fittedGeometry(link, options);
    if (elements.empty()) {
      skipped.push_back(link.name);
      continue;
    }
    const LinkPlace& at = place.at(link.name);
    nlohmann::json record = {{"link", link.name},
                             {"geometry", visual ? "visual" : "collision"},
                             {"link_origin", originJson(toOrigin(at.pose))}};
    std::vector<BodyInput> bodies;
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const UrdfGeometry& element = elements[k];
      std::string base = link.name;
      if (options.split != SplitMode::kLink && elements.size() > 1) {
        base = element.name.empty() ? link.name + "_" + std::to_string(k + 1) : element.name;
      }
      const std::string element_where =
          where + (visual ? " visual " : " collision ") + std::to_string(k);
      for (MeshPiece& piece : vertices.pieces(element, element_where, base)) {
        // A link in its own frame (no fixed joint above it) adds no rounding: skip the pass.
        const double rounding =
            at.fixed_joints == 0
                ? piece.rounding
                : piece.rounding +
                      transformRounding(at.fixed_joints, largestNorm(piece.vertices) + at.reach);
        for (Vec3& v : piece.vertices) v = at.pose * v;
        if (options.split == SplitMode::kLink && !bodies.empty()) {
          BodyInput& body = bodies.front();
          body.source += " + " + element.describe();
          body.vertices.insert(body.vertices.end(), piece.vertices.begin(), piece.vertices.end());
          body.rounding = std::max(body.rounding, rounding);
          continue;
        }
        bodies.push_back({piece.name, at.frame, element.describe(), std::move(piece.vertices),
                          rounding, record});
      }
    }
    for (BodyInput& body : bodies) out.bodies.push_back(std::move(body));
  }
  if (!skipped.empty()) {
    out.warnings.push_back(skippedLinksWarning(robot.source, skipped, options.use_visual));
  }
  // Unique names in body order (an element name may repeat a link name).
  std::set<std::string> used;
  for (BodyInput& body : out.bodies) {
    body.name =
        uniqueName(utf8Name(body.name, robot.source + ": " + body.source, out.warnings), used);
  }
  return out;
}

void applyJointSettings(Model& model, const FitConfig& config, const std::string& urdf_source) {
  std::vector<bool> has_sweep(model.frames.size(), false);
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    auto& joint = model.frames[i].joint;
    if (!joint) continue;
    if (auto it = config.joints.find(joint->name); it != config.joints.end()) {
      const JointSettings& s = it->second;
      if (s.sweep) {
        if (!sweepFits(*s.sweep, joint->type)) {
          throw InputError(config.source + ": joint '" + joint->name + "': sweep operator " +
                           toString(*s.sweep) + " does not fit a " + toString(joint->type) +
                           " joint");
        }
        joint->sweep = *s.sweep;
        has_sweep[i] = true;
      }
      if (s.acceleration) joint->acceleration = s.acceleration;
      if (s.deceleration) joint->deceleration = s.deceleration;
      if (s.uncertainty) joint->uncertainty = *s.uncertainty;
      if (s.velocity) joint->velocity = *s.velocity;
    }
    if (!(joint->velocity > 0.0)) {
      throw InputError(urdf_source + ": joint '" + joint->name +
                       "': no velocity limit (give one in --config: joints." + joint->name +
                       ".velocity)");
    }
  }
  applyDefaultSweeps(model, has_sweep);
  // Now, before the fit, and naming the URDF: what the model cannot hold (a tree deeper than
  // kMaxFrameDepth) would otherwise be found after the fit and be reported under the robot's name.
  validateModel(model, urdf_source);
}

Model robotModel(const Model& frames, const std::vector<BodyInput>& inputs,
                 const std::vector<FittedBody>& fitted) {
  Model model = frames;
  model.bodies.clear();
  model.ignore_pairs.clear();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    Body body;
    body.name = inputs[i].name;
    body.frame = inputs[i].frame;
    body.shape = fitted.at(i).shape;
    body.fit = fitJson(fitted[i].stats);
    for (const auto& [key, value] : inputs[i].record.items()) body.fit[key] = value;
    model.bodies.push_back(std::move(body));
  }
  validateModel(model, model.name);
  model.ignore_pairs = defaultIgnorePairs(model);
  validateModel(model, model.name);
  return model;
}

}  // namespace ssch::fit
