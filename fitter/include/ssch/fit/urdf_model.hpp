// From a URDF robot (urdf_loader.hpp) to what ssch-fit fits and writes: the model's frame tree
// and the bodies to fit, each with its vertices in its frame; then the finished model.
//
// Frames: the root link and every child link of a revolute, continuous or prismatic joint, in
// the file's joint order; the frame's origin is the joint origin composed with the fixed joints
// above it. A fixed joint MERGES its child link into the parent's frame: the child's geometry is
// re-expressed in that frame through the composed fixed origins (any depth of fixed joints).
// Joints keep name, type, axis (in the child link's frame, which is the model frame), limits,
// velocity limit and mimic (chains resolved); acceleration and deceleration come from the
// options or the config, or stay absent (ssch-check then needs its own defaults).
//
// Bodies: each link's collision geometry (meshes with scale and origin, circumscribed
// primitives: primitive_mesh.hpp). A link without collision geometry is skipped with a warning,
// or with `use_visual` uses its visual geometry. SplitMode kLink: one body per link, named after
// it; kFile: one per element (the element's name, else LINK_1, LINK_2, ... when a link has
// several); kNode / kMesh: mesh elements split further (mesh_split.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ssch/fit/fit_config.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/mesh_split.hpp"
#include "ssch/fit/primitive_mesh.hpp"
#include "ssch/fit/urdf_loader.hpp"
#include "ssch/model.hpp"

namespace ssch::fit {

struct RobotOptions {
  SplitMode split = SplitMode::kLink;
  bool use_visual = false;  ///< links without collision geometry use their visual geometry
  LoadOptions load;
  std::optional<double> acceleration;  ///< written into every joint (config overrides)
  std::optional<double> deceleration;
  double primitive_tolerance = kPrimitiveTolerance;
};

/// One body to fit.
struct BodyInput {
  std::string name;
  std::string frame;
  std::string source;          ///< what it was made of, " + "-joined element descriptions
  std::vector<Vec3> vertices;  ///< in `frame`
  /// How far a vertex may lie from the point the URDF and its mesh files give (BodyPoints::
  /// rounding): the mesh reader's rounding (MeshPiece::rounding), scaled, and that of the
  /// transforms into `frame`.
  double rounding = 0.0;
  /// Recorded in the body's fit block beside the fitter's statistics: "link", "geometry"
  /// (collision or visual) and "link_origin" {"xyz", "rpy"}, the link frame's pose in `frame`.
  nlohmann::json record;
};

struct RobotInput {
  Model model;  ///< name and frames; no bodies, no ignore pairs yet
  std::vector<BodyInput> bodies;
  std::vector<std::string> warnings;  ///< skipped links, ignored point and line primitives
};

/// Builds frames and bodies. Throws InputError naming the URDF and the link for unreadable
/// meshes and unresolvable paths.
RobotInput robotInput(const UrdfRobot& robot, const RobotOptions& options);

/// Applies the config's joint settings, then DESIGN.md's default sweep operator to every joint
/// the config gives none (applyDefaultSweeps, model.hpp), and validates the frames (validateModel).
/// Throws InputError naming the config and the joint for a sweep operator that does not fit the
/// joint's type, and naming the URDF (and the joint) when a joint is left without a velocity limit
/// or the frames are not a valid model.
void applyJointSettings(Model& model, const FitConfig& config, const std::string& urdf_source);

/// The finished model: the frames of `model`, one body per input with its fit block, and the
/// default ignore pairs (ignore_pairs.hpp). Validated.
Model robotModel(const Model& frames, const std::vector<BodyInput>& inputs,
                 const std::vector<FittedBody>& fitted);

/// URDF-style xyz + rpy of a rigid transform, such that originPose() gives it back (to rounding).
Origin toOrigin(const Pose& pose);

}  // namespace ssch::fit
