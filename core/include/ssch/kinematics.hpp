// Forward kinematics of a model's frame tree (paper Sec. III-B, eq. 8-10) and the structure the
// checker needs: parents, paths to the root and lowest common ancestors (Fig. 3).
//
// Joint coordinates: q holds one value per *independent* joint (joints that are not mimics), in
// the order the frames list them. A mimic joint's value is multiplier * q_master + offset.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "ssch/model.hpp"

namespace ssch {

using Pose = Eigen::Isometry3d;

/// The fixed transform of a URDF origin: translation xyz, rotation Rz(yaw) Ry(pitch) Rx(roll).
Pose originPose(const Origin& origin);

/// The joint's motion at value q: rotation about the axis by q, or translation along it by q.
Pose jointMotion(const Joint& joint, double q);

class Kinematics {
 public:
  /// `model` must have passed validateModel (parseModel does that).
  explicit Kinematics(const Model& model);

  int frameCount() const { return static_cast<int>(parent_.size()); }
  /// Parent frame index, -1 for the root.
  int parent(int frame) const { return parent_[frame]; }
  /// Index of the frame called `name`, -1 if there is none.
  int frameIndex(const std::string& name) const;
  /// Frames in an order in which every parent comes before its children.
  const std::vector<int>& topologicalOrder() const { return order_; }
  /// Frames from `frame` (included) down to the root (included).
  std::vector<int> pathToRoot(int frame) const;
  /// Lowest common ancestor of two frames.
  int lowestCommonAncestor(int a, int b) const;

  /// Number of independent joints, their names and the frame each one moves.
  int jointCount() const { return static_cast<int>(joint_names_.size()); }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  /// Index of the independent joint called `name`, -1 if none (a mimic is not independent).
  int jointIndex(const std::string& name) const;
  /// The independent joint that drives `frame` (its own or its mimic master's), -1 if fixed.
  int drivingJoint(int frame) const { return driver_[frame]; }
  /// The frame moved by independent joint `joint`.
  int jointFrame(int joint) const { return joint_frame_[joint]; }

  /// Value of the frame's joint for the independent joint vector q (mimic applied).
  double frameJointValue(int frame, std::span<const double> q) const;
  /// Pose of each frame relative to its parent at q: Origin * Motion(q).
  Pose localPose(int frame, std::span<const double> q) const;
  /// Poses of all frames relative to the root at q; `world` must have frameCount() entries.
  void worldPoses(std::span<const double> q, std::span<Pose> world) const;

  const Frame& frame(int index) const { return frames_[index]; }

 private:
  std::vector<Frame> frames_;
  std::vector<int> parent_;
  std::vector<int> depth_;
  std::vector<int> order_;
  std::vector<Pose> origin_;
  std::vector<std::string> joint_names_;
  std::vector<int> driver_;
  std::vector<int> joint_frame_;
};

}  // namespace ssch
