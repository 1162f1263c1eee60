#include "ssch/fit/ignore_pairs.hpp"

#include <algorithm>

#include "ssch/gjk.hpp"
#include "ssch/kinematics.hpp"

namespace ssch::fit {

std::vector<double> zeroConfiguration(const Model& model) {
  const Kinematics kinematics(model);
  std::vector<double> q(kinematics.jointCount(), 0.0);
  for (int j = 0; j < kinematics.jointCount(); ++j) {
    const Joint& joint = *kinematics.frame(kinematics.jointFrame(j)).joint;
    if (joint.type != JointType::kContinuous) q[j] = std::clamp(0.0, joint.lower, joint.upper);
  }
  return q;
}

std::vector<IgnorePair> defaultIgnorePairs(const Model& model) {
  const Kinematics kinematics(model);
  const std::size_t n = model.bodies.size();
  std::vector<int> frame(n);
  for (std::size_t i = 0; i < n; ++i) frame[i] = kinematics.frameIndex(model.bodies[i].frame);

  std::vector<IgnorePair> out;
  std::vector<std::pair<std::size_t, std::size_t>> others;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const int fa = frame[a];
      const int fb = frame[b];
      if (fa == fb || kinematics.parent(fa) == fb || kinematics.parent(fb) == fa) {
        out.push_back({model.bodies[a].name, model.bodies[b].name, kAdjacentReason});
      } else {
        others.emplace_back(a, b);
      }
    }
  }

  const std::vector<double> q = zeroConfiguration(model);
  std::vector<Pose> world(kinematics.frameCount());
  kinematics.worldPoses(q, world);
  std::vector<std::vector<Vec3>> placed(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const Vec3& p : model.bodies[i].shape.points()) placed[i].push_back(world[frame[i]] * p);
  }
  for (const auto& [a, b] : others) {
    const GjkResult d = gjkDistance({placed[a], model.bodies[a].shape.radius()},
                                    {placed[b], model.bodies[b].shape.radius()});
    if (d.lower <= 0.0) out.push_back({model.bodies[a].name, model.bodies[b].name, kOverlapReason});
  }
  return out;
}

}  // namespace ssch::fit
