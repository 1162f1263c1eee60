#include "ssch/kinematics.hpp"

#include <algorithm>
#include <map>

namespace ssch {

Pose originPose(const Origin& origin) {
  Pose pose = Pose::Identity();
  pose.translation() = origin.xyz;
  pose.linear() = (Eigen::AngleAxisd(origin.rpy.z(), Vec3::UnitZ()) *
                   Eigen::AngleAxisd(origin.rpy.y(), Vec3::UnitY()) *
                   Eigen::AngleAxisd(origin.rpy.x(), Vec3::UnitX()))
                      .toRotationMatrix();
  return pose;
}

Pose jointMotion(const Joint& joint, double q) {
  Pose motion = Pose::Identity();
  const Vec3 axis = joint.axis.normalized();
  if (joint.type == JointType::kPrismatic) {
    motion.translation() = q * axis;
  } else {
    motion.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return motion;
}

Kinematics::Kinematics(const Model& model) : frames_(model.frames) {
  const int n = static_cast<int>(frames_.size());
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index[frames_[i].name] = i;
  parent_.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    if (!frames_[i].parent.empty()) parent_[i] = index.at(frames_[i].parent);
  }
  depth_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    for (int at = parent_[i]; at >= 0; at = parent_[at]) ++depth_[i];
  }
  order_.resize(n);
  for (int i = 0; i < n; ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return depth_[a] < depth_[b]; });
  origin_.reserve(n);
  for (const Frame& frame : frames_) origin_.push_back(originPose(frame.origin));

  std::map<std::string, int> joint_index;
  for (int i = 0; i < n; ++i) {
    const auto& joint = frames_[i].joint;
    if (joint && !joint->mimic) {
      joint_index[joint->name] = static_cast<int>(joint_names_.size());
      joint_names_.push_back(joint->name);
      joint_frame_.push_back(i);
    }
  }
  driver_.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    const auto& joint = frames_[i].joint;
    if (joint) driver_[i] = joint_index.at(joint->mimic ? joint->mimic->joint : joint->name);
  }
}

int Kinematics::frameIndex(const std::string& name) const {
  for (int i = 0; i < frameCount(); ++i) {
    if (frames_[i].name == name) return i;
  }
  return -1;
}

int Kinematics::jointIndex(const std::string& name) const {
  const auto it = std::find(joint_names_.begin(), joint_names_.end(), name);
  return it == joint_names_.end() ? -1 : static_cast<int>(it - joint_names_.begin());
}

std::vector<int> Kinematics::pathToRoot(int frame) const {
  std::vector<int> path;
  for (int at = frame; at >= 0; at = parent_[at]) path.push_back(at);
  return path;
}

int Kinematics::lowestCommonAncestor(int a, int b) const {
  while (depth_[a] > depth_[b]) a = parent_[a];
  while (depth_[b] > depth_[a]) b = parent_[b];
  while (a != b) {
    a = parent_[a];
    b = parent_[b];
  }
  return a;
}

double Kinematics::frameJointValue(int frame, std::span<const double> q) const {
  const auto& joint = frames_[frame].joint;
  const double master = q[driver_[frame]];
  return joint->mimic ? joint->mimic->multiplier * master + joint->mimic->offset : master;
}

Pose Kinematics::localPose(int frame, std::span<const double> q) const {
  const auto& joint = frames_[frame].joint;
  if (!joint) return origin_[frame];
  return origin_[frame] * jointMotion(*joint, frameJointValue(frame, q));
}

void Kinematics::worldPoses(std::span<const double> q, std::span<Pose> world) const {
  for (const int frame : order_) {
    const Pose local = localPose(frame, q);
    world[frame] = parent_[frame] < 0 ? local : world[parent_[frame]] * local;
  }
}

}  // namespace ssch
