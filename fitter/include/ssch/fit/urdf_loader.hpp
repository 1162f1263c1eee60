// Reading a URDF robot with urdfdom into plain data: links with their collision and visual
// geometry, joints with origins, axes, limits and mimic, in the order the file lists them
// (urdfdom keeps them in maps sorted by name; the file order is read from the XML with TinyXML,
// which urdfdom itself parses with).
//
// Everything the model needs is checked here, so a bad robot is refused before anything is
// fitted: urdfdom's own errors (malformed XML, a missing parent or child link, two roots, a
// cycle), and beyond them text that is not UTF-8, non-finite numbers, zero axes, mimics of
// unknown joints and mimic cycles, unsupported joint types (floating, planar) and unresolvable
// mesh paths. Every error is an InputError with one line that starts with the URDF file and
// names the link or joint (or the line).
//
// Mesh paths: `package://NAME/REST` resolves to DIR/REST with DIR from the `packages` map
// (--package-path NAME=DIR), else from the ROS_PACKAGE_PATH entries (ROS 1: ENTRY/NAME, or ENTRY
// itself if it is called NAME), else from the AMENT_PREFIX_PATH entries (ROS 2: PREFIX/share/NAME,
// where colcon installs a package's files), else from the URDF's folder or an ancestor of it
// called NAME.
// `file://PATH` is PATH; any other path is relative to the URDF's folder unless absolute.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ssch/kinematics.hpp"
#include "ssch/model.hpp"

namespace ssch::fit {

/// One <collision> or <visual> element of a link.
struct UrdfGeometry {
  enum class Kind { kMesh, kBox, kCylinder, kSphere };
  Kind kind = Kind::kMesh;
  Pose origin = Pose::Identity();  ///< link frame <- element frame
  std::string name;                ///< the element's name attribute (may be empty)
  std::string filename;            ///< mesh: as written in the URDF
  std::filesystem::path file;      ///< mesh: the resolved file, empty if it cannot be
  /// mesh: why `file` is empty (one line naming the URDF, link and path). Only the elements that
  /// are used are an error, so an unused visual element with a bad path does not stop the run.
  std::string problem;
  Vec3 scale = Vec3::Ones();  ///< mesh: per-axis scale
  Vec3 size = Vec3::Zero();   ///< box: full side lengths
  double radius = 0.0;        ///< cylinder, sphere
  double length = 0.0;        ///< cylinder, along the element's z axis

  /// "meshes/a.stl", "box 0.1 x 0.2 x 0.3", "cylinder r 0.05 l 0.2", "sphere r 0.1".
  std::string describe() const;
};

struct UrdfLink {
  std::string name;
  std::vector<UrdfGeometry> collision;
  std::vector<UrdfGeometry> visual;
};

struct UrdfJoint {
  std::string name;
  std::string type;  ///< "revolute", "continuous", "prismatic" or "fixed"
  std::string parent;
  std::string child;
  Pose origin = Pose::Identity();  ///< parent link frame <- joint (= child link) frame
  Vec3 axis = Vec3::UnitX();       ///< unit vector in the child frame (URDF's default is x)
  double lower = 0.0;
  double upper = 0.0;
  std::optional<double> velocity;  ///< absent when the URDF gives none (continuous joints)
  /// The mimic resolved to an independent master: chains (a mimics b mimics c) are composed.
  std::optional<Mimic> mimic;
};

struct UrdfRobot {
  std::string name;
  std::string source;             ///< the URDF file as given
  std::vector<UrdfLink> links;    ///< in file order
  std::vector<UrdfJoint> joints;  ///< in file order
  std::string root;               ///< the root link
};

/// Package name -> folder, from --package-path NAME=DIR.
using PackagePaths = std::map<std::string, std::filesystem::path>;

/// Reads and checks a URDF. Throws InputError (one line starting with the file name).
UrdfRobot loadUrdf(const std::filesystem::path& file, const PackagePaths& packages = {});

/// Parses "NAME=DIR" of --package-path; throws InputError on a malformed entry.
std::pair<std::string, std::filesystem::path> parsePackagePath(const std::string& entry);

}  // namespace ssch::fit
